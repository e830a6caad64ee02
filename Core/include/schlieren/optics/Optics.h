#pragma once
// The schlieren bench after the test section: a schlieren head (ideal or thick
// lens) focusing the light onto a cutoff (knife edge, circular or annular stop)
// in its focal plane, an extended source (slit or circle) whose image sits on
// that cutoff, and a camera focused on the test section. The cutoffs' shapes
// are types of their own (Cutoff.h).
//
// Coordinates on the cutoff plane are image axes (u, v) in metres, relative to
// the lens axis' focal point: an undisturbed ray of the centre of the source
// lands at (0, 0); a deflection eps moves it by f2 eps (f2 the focal length).
#include "schlieren/optics/BenchSettings.h"
#include "schlieren/optics/Cutoff.h"
#include "schlieren/support/Point2.h"
#include "schlieren/support/Vec3.h"

#include <vector>

namespace schlieren {

// A ray in the lens frame: z along the light from the medium's mid-plane, (x, y)
// = image (u, v) relative to the lens axis. Returns false if the ray misses the
// aperture or is totally reflected inside the glass; else its cutoff-plane point.
bool toCutoffPlane(const SchlierenLens& lens, const Vec3& position, const Vec3& direction,
                   Point2& cutoffPoint);

// The cutoff resolved for the bench's source image (validates both). Resolve
// once before tracing.
ResolvedCutoff resolveCutoff(const SchlierenSetup& s);

// Exact fraction of the source image, displaced by `shift` on the cutoff plane,
// that passes the cutoff (the analytic source model). Resolves the cutoff on
// every call: for many points use resolveCutoff(s).passing(shift).
double transmittedFraction(const SchlierenSetup& s, const Point2& shift);

// Points spread evenly over the source image (cutoff-plane offsets, m):
// a stratified grid over the slit (rows across the edge; rows only where the
// cutoff varies only across it), a sunflower over the circle.
std::vector<Point2> sourceSamples(const ExtendedSource& source, const ResolvedCutoff& cutoff);

} // namespace schlieren
