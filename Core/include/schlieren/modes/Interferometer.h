#pragma once
// A Mach-Zehnder interferometer: the object arm is the shadowgraph's beam
// mesh, carried to the focus plane with each vertex's optical path; a plane
// reference wave of the same irradiance (1) joins it on the film:
//   I = [I_obj + 1 + 2 sqrt(I_obj) cos(dphi)] / 4,
//   dphi = 2 pi (OPD - t . x) / lambda,
// x the film point from the film's centre, t the reference's tilt (0: the
// infinite fringe), OPD the object ray's optical path against undisturbed
// ambient light. Undisturbed light in phase gives 1.
//
// Each beam's phase is linear over its triangle on the film (its vertices'
// values) and its irradiance I_b uniform, so its term 2 sqrt(I_b) cos(dphi)
// is integrated exactly over each pixel's part of it (depositCosine). Where
// beams overlap (past a caustic) each interferes with the reference only: the
// cross terms between object beams are left out. A phase varying by more
// than pi across a beam is beyond what its vertices resolve (use a finer
// BeamSubdivision).
#include "schlieren/imager/Imager.h"
#include "schlieren/modes/InterferometerSettings.h"

#include <array>

namespace schlieren {

// The interferogram as `irradiance`; `power` is the object arm's budget (the
// shadowgraph's), the source-plane map as for the shadowgraph.
template <class M>
ShadowgraphImage renderInterferogram(const M& medium, const ShadowgraphConfig& config,
                                     const InterferometerSetup& setup,
                                     ProgressObserver* progress = nullptr);

} // namespace schlieren

#include "schlieren/modes/InterferometerImpl.h"
