#pragma once
// A refractive-index field on a curvilinear structured grid (vtkStructuredGrid
// layout): point coordinates X(i,j,k) and point samples of n. Both the map
// X(xi) and n(xi) are cardinal cubic B-splines in logical space xi; a world
// point is located by Newton's method on X(xi) = p, and grad n = J^-T dn/dxi.
//
// Approximations, stated here once:
//  - The map is the spline through the given points, so between points it is
//    exact only for affine grids; otherwise its error is O(h^4) like n's.
//  - The coordinates are extended past each face by point reflection
//    (X(-k) = 2 X(0) - X(k)), which reproduces affine maps exactly but sets
//    the map's second derivative across a face to zero there: near faces the
//    map is only O(h^2) accurate on a curved grid.
//  - n uses the whole-sample mirror of SplineMedium (point data): like there,
//    fields should be near ambient at the faces.
//  - Location assumes the map is one-to-one on [-1, N] per axis (beyond the
//    faces, into the reflection). Periodic grids (a full 360-degree O-grid)
//    and grids that fold onto themselves are not supported.
#include "schlieren/medium/DeflectionColumns.h"
#include "schlieren/medium/Lattice.h"
#include "schlieren/medium/Medium.h"
#include "schlieren/support/Parallel.h"
#include "schlieren/support/Vec3.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace schlieren {

// Where a grid lies in the whole grid it is a piece of (a distributed
// render). The construction then takes from the whole what would otherwise
// depend on the piece: Newton's tolerance, the locator's bins and the quiet
// bricks laid over the whole's bounds, logical coordinates in the whole's
// indices. With kGhosts ghost layers around its owned cells, a piece's
// coefficients, seeds, quiet flags and located xi over those cells are the
// whole's bit for bit (the prefilter's direct form reaches 28 samples).
struct CurvilinearFrame {
  static constexpr int kGhosts = 48;
  std::array<int, 3> wholeDims{0, 0, 0}; // points per axis; 0: this grid is the whole
  std::array<int, 3> offset{0, 0, 0};    // this grid's first point in the whole's indices
  Box wholeBounds;                       // the whole grid's points' bounding box
  bool isWhole() const { return wholeDims[0] == 0; }
};

class CurvilinearMedium {
public:
  // dims: points per axis (>= 4 each). points: 3 * count doubles, (x, y, z)
  // per point, i fastest, then j, then k (VTK order). samples: count values of
  // n. Throws InvalidInput for wrong sizes, non-finite coordinates or n,
  // non-positive n or ambient index, and for cells where det(dX/dxi) <= 0 at a
  // grid point (degenerate or left-handed grids; reverse one axis for the
  // latter). The inputs are not modified.
  // quietTolerance (units of n; 0: none) marks world-space bricks where n's
  // spline stays that close to ambient; rays cross them as straight lines
  // (see quietDistance). Building runs on as many threads as ex allows.
  CurvilinearMedium(const std::array<int, 3>& dims, const double* points,
                    std::size_t pointValueCount, const double* samples, std::size_t sampleCount,
                    double ambientIndex, const ExecutionSettings& ex = {},
                    double quietTolerance = 1e-10, const CurvilinearFrame& frame = {});

  // Bytes held at the peak of building from `samples` points: coordinates,
  // the coefficients of the map and of n, the locator and the quiet map.
  static double estimatedBuildBytes(double samples) {
    return samples * (24.0 + 2 * 4 * 8.0 + 14.0 + 28.0);
  }

  // n and world-space grad n; the ambient index and zero gradient where p is not
  // in the grid. Deterministic: depends on p alone, never on earlier calls.
  MediumSample sample(const Vec3& worldPoint) const;
  Box bounds() const { return bounds_; } // the points' bounding box
  double ambientIndex() const { return ambient_; }

  // Logical coordinates xi (in [0, N-1] per axis, the whole grid's indices)
  // with X(xi) = p to within ~1e-12 of the whole grid's extent; false where p
  // lies outside the grid or Newton did not converge from any seed tried.
  bool locate(const Vec3& worldPoint, Vec3& xi) const;
  // The spline map X(xi) and its Jacobian columns dX/dxi_a (for tests).
  Vec3 worldFromLogical(const Vec3& xi, Vec3* jacobianColumns = nullptr) const;

  // An upper bound of the integral of |grad n| / n along any path that
  // crosses the bounds once along world axis `axis` (rad), and the same tile
  // by tile across the axis and layer by layer along it (DeflectionColumns.h),
  // from the coefficients of n and of the map (CurvilinearColumns.cpp): what
  // the imager's launch margin follows from. INFINITY where n may reach 0, or
  // a tile's where a cell's Jacobian cannot be kept from singular.
  double deflectionBound(int axis) const;
  DeflectionColumns deflectionColumns(int axis) const;
  // Those of the cells floor(xi) in [cellLo, cellHi) (whole indices, -1 ..
  // N - 1 per axis) over the whole grid's tiles: the ranks' pieces, each of its
  // owned cells, combine by maxima (and the lowest index by minimum) into the
  // whole's. boundOf: deflectionBound from whole columns.
  DeflectionColumns deflectionColumns(int axis, const std::array<long, 3>& cellLo,
                                      const std::array<long, 3>& cellHi) const;
  static double boundOf(const DeflectionColumns& columns);

  const std::array<int, 3>& dims() const { return dims_; }
  std::size_t storageBytes() const {
    return coeff_.size() * sizeof(double) + seeds_.size() * sizeof(std::uint32_t) +
           predictors_.size() * sizeof(double) + quiet_.size();
  }

  // Straight-line distance from p along unit dir through quiet bricks only:
  // 0 if p's brick is not quiet, INFINITY if the run reaches the bounds' edge.
  // A brick is quiet when no grid cell whose image may reach into it (the box
  // of its coordinate coefficients, which holds the spline's image) has an n
  // coefficient in its support farther than the tolerance from ambient; the
  // bounding box's parts outside the grid are ambient by definition.
  double quietDistance(const Vec3& worldPoint, const Vec3& dir) const;
  double quietFraction() const; // share of bricks marked quiet

  // Per locator bin of this grid, 1 where the image of a cell outside
  // [cellLo, cellHi) (whole indices; past the whole's faces, a lookup's cell
  // is the face cell) may reach: the box of its coordinate coefficients,
  // widened by twice Newton's tolerance (its residual and the sums'
  // round-off). A point in the bounds whose bin holds 0 is located in those
  // cells or in none, so a piece owning them keeps it without a search
  // (CurvilinearOwner::keeps); the boxes err only towards searching.
  std::vector<std::uint8_t> binsReachedOutside(const std::array<long, 3>& cellLo,
                                               const std::array<long, 3>& cellHi,
                                               const ExecutionSettings& ex = {}) const;
  // The locator bin of a point in the bounds (an index into those flags).
  std::size_t binOf(const Vec3& worldPoint) const {
    long b[3];
    return binOf(worldPoint, b);
  }

  // What locate() did for one point, for diagnostics and tests.
  struct LocateInfo {
    int iterations = 0; // Newton steps over all seeds tried
    int seedsTried = 0;
  };
  bool locate(const Vec3& worldPoint, Vec3& xi, LocateInfo& info) const;

private:
  static constexpr int kPad = 2;
  static constexpr int kChannels = 4; // x, y, z, n - ambient

  // Construction, step by step (in this order; each throws InvalidInput).
  void scanPoints(const double* points, const double* samples); // bounds_
  void placeFrame(const CurvilinearFrame& frame);               // frame_, tolerance_
  void rejectClosedGrid(const double* points) const;
  void checkCells(const double* points, const ExecutionSettings& ex) const;
  void buildCoefficients(const double* points, const double* samples, const ExecutionSettings& ex);
  void storePadded(const std::vector<double> (&unpadded)[kChannels], const ExecutionSettings& ex);
  void checkSplineMap(const ExecutionSettings& ex) const;
  void buildLocator(const double* points, const ExecutionSettings& ex);
  std::vector<std::size_t> nearestPoints(const double* points) const;
  void fillEmptyBins(std::vector<std::size_t>& seed, const double* points) const;
  Vec3 binCentre(std::size_t bin) const;
  void buildQuietMap(double tolerance, const ExecutionSettings& ex);
  // Per padded index q, the box (floats rounded outwards) of the coordinate
  // coefficients in the 4^3 window from q: the image of the cell whose taps
  // start there lies in it.
  void supportBoxes(std::vector<float> (&lo)[3], std::vector<float> (&hi)[3],
                    const ExecutionSettings& ex) const;
  // The quiet map's world bricks of about 8^3 points each over frame_ (sets
  // qBricks_ and qEdge_); the count per axis.
  std::array<long, 3> layQuietBricks();

  // Values of all 4 channels at xi and their derivatives along each xi axis.
  void evaluate(const Vec3& xi, double value[4], double deriv[3][4]) const;
  enum class Newton { Converged, Outside, Failed };
  // On Converged, value and deriv hold the evaluation at the final xi.
  Newton newton(const Vec3& p, Vec3& xi, int& iterations, double value[4],
                double deriv[3][4]) const;
  bool locate(const Vec3& p, Vec3& xi, LocateInfo& info, double value[4], double deriv[3][4]) const;
  // The first guess for p: bin `home`'s seed moved by the bin's affine predictor.
  Vec3 predictedSeed(std::size_t home, const Vec3& p) const;
  std::size_t binOf(const Vec3& p, long b[3]) const;
  long binAlong(int axis, double x) const; // this grid's bin along one axis, clamped to it

  std::array<int, 3> dims_;
  std::array<int, 3> whole_;  // the whole grid's points per axis (dims_ when whole)
  std::array<long, 3> off_{}; // this grid's first point in the whole's indices
  Box frame_;                 // the whole grid's bounds: bins and bricks lie over it
  long binLo_[3] = {0, 0, 0}; // this grid's first bin in the whole's bins
  long wholeBins_[3] = {1, 1, 1};
  Lattice grid_; // the points
  double ambient_;
  Box bounds_;
  double tolerance_;          // world-space residual accepted by Newton
  Lattice padded_;            // the coefficients: grid_ and kPad more on every side
  std::vector<double> coeff_; // padded, 4 channels interleaved per coefficient

  // Quiet map: uniform world bricks over frame_, 1 where quiet; empty: none.
  Lattice qBricks_{1, 1, 1};
  Vec3 qEdge_; // brick edge per axis, metres
  std::vector<std::uint8_t> quiet_;

  // Locator: uniform bins over frame_ (those over bounds_ kept), each holding the logical index of
  // a grid point near its centre (empty bins inherit a neighbour's).
  Lattice bins_{1, 1, 1};
  Vec3 binInv_;                      // bins per metre
  std::vector<std::uint32_t> seeds_; // 3 per bin
  // Per bin, the seed's world position and inverse Jacobian (12 doubles): one
  // free affine step towards p before Newton, which then needs fewer steps.
  std::vector<double> predictors_;
};

} // namespace schlieren
