#pragma once
// A smooth field from samples scattered over a volume (the cells or points of
// an unstructured mesh, of several blocks that may overlap): its values on a
// uniform lattice by moving least squares, which the cubic B-spline of the
// lattice then interpolates (C2, as a shadowgraph needs; linear probing would
// put the mesh's kinks into grad n).
//
// Each sample weighs in with a Wendland C4 function of its distance, scaled
// by the sample's own reach: an axis-aligned ellipsoid from its cell's sides,
// wide enough to hold about kFitNeighbours samples (kCubicFitNeighbours at
// degree 3). The fit is therefore smooth wherever its basis stays the same
// (it shrinks near the data's edges), follows graded meshes and blends
// overlapping blocks without a seam. The basis is the 10 quadratics about the
// weighted centroid (degree 3: and the 10 cubics, blended in as more samples
// reach, where the samples spread along all three axes; on a plane the fit
// stays quadratic): quadratics are reproduced exactly (second-order
// consistency), and where the
// samples do not determine every term (all on one plane: a 2D mesh extruded
// one cell thick; a corner of the data) the terms they leave undetermined are
// dropped by a pivoted Cholesky factorisation, so the fit stays constant along
// the missing direction. It pivots degree by degree, so that of dependent
// terms (on two planes, the points of a mesh one cell thick: 1, z and z^2)
// the highest-degree one goes. Where the data is thinner than a support
// (sampleReach), the supports widen across it.
#include "schlieren/medium/Grid.h"
#include "schlieren/support/Parallel.h"
#include "schlieren/support/Progress.h"

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace schlieren {

// Samples a reach holds on average (the support's volume over the volume a
// sample stands for; about 2.9 cells): enough that the Wendland weights'
// effective count, (sum w)^2 / sum w^2, lets the quadratic terms be fitted
// (measured: the node error then falls as h^3). The reach is never below the
// cell's own sides.
inline constexpr double kFitNeighbours = 120.0;
// Samples a reach holds for the cubic basis (degree 3): its 20 terms are
// blended in as the effective count rises from 20 to 26 (about 35 at this
// reach).
inline constexpr double kCubicFitNeighbours = 250.0;

struct ScatteredSamples {
  std::vector<double> position; // 3 per sample, metres
  std::vector<double> extent;   // 3 per sample: its cell's bounding-box sides, metres
  std::vector<double> volume;   // per sample: the volume it stands for, m^3
  std::vector<double> value;    // per sample
  // The fit's polynomial degree asked for: 2, the quadratics (the default);
  // 3, the cubics too, where enough samples reach (kCubicFitNeighbours in
  // reach, at about 3 times the quadratic fit's cost), which lowers a film's
  // error from scattered samples by 2 to 3 times (ReconstructionDegree).
  // fitDegree() is the one the fit takes.
  int degree = 2;
  // The whole data's extent along each axis, metres (its bounding box; the
  // same on every rank; infinite where unknown). Where a sample's support
  // would run past the data on both sides (a mesh a few cells thick; a 2D
  // case extruded one cell thick), the support is sized to hold as many
  // samples, in effect, as it holds inside a volume (sampleReach).
  std::array<double, 3> thickness{kUnbounded, kUnbounded, kUnbounded};
  // Axes across which every sample lies on one plane (the cell centres of a
  // mesh one cell thick): their positions spread over less than a tenth of
  // the data's thickness there. No term of the fit is fixed along them.
  std::array<bool, 3> flat{false, false, false};
  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  std::size_t size() const { return value.size(); }
  // The degree the fit takes: the cubics need samples spread along all
  // three axes, so on flat data degree 3 is the quadratic fit, reach and all.
  int fitDegree() const { return degree == 3 && !(flat[0] || flat[1] || flat[2]) ? 3 : 2; }
  // No samples, this one's fit settings (degree, thickness, flat axes): for
  // the same samples rebuilt in another order or on another rank.
  ScatteredSamples sameSettings() const {
    ScatteredSamples s;
    s.degree = degree;
    s.thickness = thickness;
    s.flat = flat;
    return s;
  }
  // The thickness from the data's bounds (metres) and the flat axes from
  // the extremes of every rank's samples' positions (positionExtremes).
  void setShape(const Box& bounds, const double lo[3], const double hi[3]);
  // Throws InvalidInput (naming the sample) for mismatched sizes, non-finite
  // positions or values, non-positive sides or volumes, or no sample at all.
  void validate() const;
};

// The samples' resolving length, metres: the median over samples of
// sqrt(volume / longest side) (a cell's size across its thin directions: a
// cube's side, the in-plane size of a one-cell-thick slab).
double typicalSampleSpacing(const ScatteredSamples& samples);

// The least and greatest position along each axis of the samples, metres
// (infinities where there are none).
void positionExtremes(const ScatteredSamples& samples, double lo[3], double hi[3]);

// The support's half-axes of sample i, metres (3 values): the ellipsoid of
// its cell's sides that holds kFitNeighbours samples of its volume (within a
// few sides); where the data is thinner than that along an axis, the one
// whose Wendland weights count as many samples in effect within the data as
// that ellipsoid does in a volume (times the share of the quadratic terms
// left where the samples are flat along an axis, which fix no term there).
void sampleReach(const ScatteredSamples& samples, std::size_t i, double reach[3]);

struct LatticeFit {
  std::vector<double> values; // per lattice node, x fastest; NaN where no sample reaches
  // Per node: 0 where no sample's support holds it; 1 where the fit holds the
  // quadratics; 2 where it holds fewer terms (counted in `reduced`).
  std::vector<unsigned char> reached;
  std::size_t unreached = 0;
  // Reached nodes of this fit (a piece's ghosts included) whose effective
  // count of samples was below the quadratic terms, so the fit held fewer.
  std::size_t reduced = 0;
};

// The fit at every node of `lattice` (point-centred). Deterministic: each
// node's sums run over its samples in their order, whatever the threads.
// Returns empty values if cancelled through `progress`.
LatticeFit fitOnLattice(const ScatteredSamples& samples, const UniformGrid& lattice,
                        const ExecutionSettings& ex = {}, ProgressObserver* progress = nullptr);

// The nodes [lo, lo + dims) of a lattice (a piece of it and its ghosts).
struct NodeBox {
  std::array<int, 3> lo{0, 0, 0}, dims{0, 0, 0};
};

// The fit at the nodes `box` of `lattice` (values x fastest over the box),
// the samples' values taken about `reference` (fitReference of the whole
// input's samples). Each node's sums are fitOnLattice's bit for bit when
// `samples` holds every sample whose support reaches the box, in the whole
// input's order: a piece fitted on each rank is then the whole fit's.
LatticeFit fitLatticePiece(const ScatteredSamples& samples, const UniformGrid& lattice,
                           const NodeBox& box, double reference, const ExecutionSettings& ex = {},
                           ProgressObserver* progress = nullptr);

// The value the fit takes the samples about: their mean, summed exactly
// (ExactSum), so that ranks holding parts of them agree on it bit for bit.
double fitReference(const ScatteredSamples& samples);

// Node index range [lo, hi] per axis of `lattice` that sample i's support
// covers; false if it covers none.
bool sampleCoversNodes(const ScatteredSamples& samples, std::size_t i, const UniformGrid& lattice,
                       long lo[3], long hi[3]);

// The warning for a fit that held fewer than the quadratic terms at most of
// its reached nodes (LatticeFit::reduced), empty otherwise; `what`: the
// nodes' name in it.
std::string reducedFitWarning(double reduced, double reached, const char* what = "lattice nodes");

// Bytes fitLatticePiece(s, g, box, ...) holds at its peak besides the
// samples: the lattice's values and flags, the samples' reaches, and the
// bins' references to the samples, counted (one pass over the samples).
double estimatedFitBytes(const ScatteredSamples& s, const UniformGrid& g, const NodeBox& box);

} // namespace schlieren
