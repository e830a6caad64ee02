#pragma once
// A refractive-index field given on nested levels of refinement (block AMR:
// vtkOverlappingAMR, AMReX, FLASH), traced without one lattice at the finest
// spacing: each level keeps a cubic B-spline of its own samples, over patches
// where it has data, and the levels are blended by a C2 partition of unity,
//   n = w_l s_l + (1 - w_l) n_(l-1)   (n_0 = s_0), recursively,
// where w_l is the cubic B-spline of level l's coverage indicator eroded by
// kBandCells cell: 1 from 2.5 cells inside its data, 0 from half a cell past
// them (where the level's ghosts, the levels below, still hold its spline),
// C2 across, as the splines are. The
// splines' line solves end with a vanishing fourth difference, so a cubic is
// reproduced exactly on every level, and the blend with it.
#include "schlieren/medium/DeflectionColumns.h"
#include "schlieren/medium/Lattice.h"
#include "schlieren/medium/Medium.h"
#include "schlieren/support/Vec3.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace schlieren {

// How a level's spline line ends (see exactCubicCoefficients).
enum class LineEnd { ExactCubic, MirrorHalfSample, Linear };

// One box of a level: cells lo .. lo + cells - 1 of that level's lattice,
// their values of n cell by cell, x fastest.
struct LevelBox {
  std::array<int, 3> lo{0, 0, 0};
  std::array<int, 3> cells{0, 0, 0};
  std::vector<double> n;
};

// Cell-centred levels over one box: level l has spacing spacing0 / ratio^l,
// cell (0, 0, 0) of every level has its low corner at `origin`. Level 0's
// boxes tile the domain (cells 0 .. cells0 - 1); a finer level's boxes lie in
// it, do not overlap each other, and win where they lie over coarser cells.
struct LevelHierarchy {
  Vec3 origin;
  Vec3 spacing0{1, 1, 1};
  std::array<int, 3> cells0{0, 0, 0};
  int ratio = 2;
  std::vector<std::vector<LevelBox>> levels;
  // How every level's spline ends at the domain's faces. Mirrored (the
  // default) as the uniform route's cells are: local, so a feature near one
  // face cannot ring at the far one on a level of a few cells, and exact at
  // a symmetry plane. Linear continues the data's slope; ExactCubic
  // continues them as a cubic (graded meshes, whose faces hold the wall's
  // layer; the tests of cubic reproduction; on a level of a few cells it
  // rings where a feature lies a few cells in from a face).
  LineEnd faces = LineEnd::MirrorHalfSample;
  // The level-0 cells [regionLo, regionHi) that the boxes cover: the whole
  // domain (regionHi 0), or a piece of it cut from the whole (cutLevels,
  // LevelPieces.h), every level's boxes clipped to it in the whole's cell
  // indices. A piece's faces inside the domain are cuts, not data edges.
  std::array<int, 3> regionLo{0, 0, 0}, regionHi{0, 0, 0};
  // A piece's owned level-0 cells [ownedLo, ownedHi), within its region: the
  // cells whose residuals and bounds it answers for (the others are another
  // piece's).
  std::array<int, 3> ownedLo{0, 0, 0}, ownedHi{0, 0, 0};
  // A piece's copy of the whole's boxes per level, their cells only (n
  // empty): its clusters, weights and marks are laid as the whole's.
  std::vector<std::vector<LevelBox>> layout;
  bool isPiece() const;
  // Throws InvalidInput naming the level, the box and the remedy.
  void validate() const;
  double samples() const; // every box's cells, covered ones included
  Vec3 spacing(int level) const;
};

class LevelMedium {
public:
  // Cells by which a level's data are eroded before the indicator's spline
  // makes its weight: the least that keeps its lookups within its ghosts.
  // The blend then runs over the 3 cells from half a cell past the data, so
  // that a level as thin as 4 cells (ParaView's AMR Gaussian Pulse Source's
  // blocks) reaches full weight; an erosion of 3 left such a level at most
  // 5/6 and the coarse level, unresolved there, carried the feature.
  static constexpr int kBandCells = 1;
  // Cells inward of a level's data edge from which its weight is 1.
  static constexpr double kFullWeightCells = kBandCells + 1.5;
  // Cells a level's spline reaches past its data, filled from the levels
  // below it (prolongation), so its line solves end away from the blend.
  static constexpr int kGhostCells = 2;

  // The hierarchy's values are copied; ambient NaN: level 0's boundary mean.
  // A piece (cutLevels) is the whole's medium over its region: every lookup
  // in its owned cells gives the whole's n and grad n to the bit; it takes
  // the whole's ambient index (the pieces' levelFaceSum merged).
  explicit LevelMedium(const LevelHierarchy& h, double ambientIndex = NAN);

  MediumSample sample(const Vec3& p) const {
    if (!(p.x >= box_.lo.x && p.x <= box_.hi.x && p.y >= box_.lo.y && p.y <= box_.hi.y &&
          p.z >= box_.lo.z && p.z <= box_.hi.z))
      return {ambient_, {}};
    MediumSample s = composite(int(levels_.size()) - 1, p);
    s.n += ambient_;
    return s;
  }
  // A batch of points (Medium.h), each sampled as above: the trace then
  // runs its stages across the rays (LaneBatch.h); lanes past count repeat
  // point 0's sample.
  void sampleMany(const PointBatch& p, int count, SampleBatch& s) const {
    for (int i = 0; i < kBatch; ++i) {
      const MediumSample q = i < count || i == 0
                                 ? sample({p.x[i], p.y[i], p.z[i]})
                                 : MediumSample{s.n[0], {s.gx[0], s.gy[0], s.gz[0]}};
      s.n[i] = q.n, s.gx[i] = q.grad.x, s.gy[i] = q.grad.y, s.gz[i] = q.grad.z;
    }
  }
  Box bounds() const { return box_; }
  double ambientIndex() const { return ambient_; }
  // The finest level's knots; knotSpacing(level) a level's. Every level's
  // cell centres are its knots, so bounds().lo is at knot -1/2 on each.
  Vec3 knotSpacing() const { return levels_.back().h; }
  Vec3 knotSpacing(int level) const { return levels_[std::size_t(level)].h; }
  double boundsKnot() const { return -0.5; }
  // The finest level whose data shape n anywhere on the segment r .. r +
  // reach dir (a level's weight above 0 there): the trace steps on that
  // level's knots (Trace.h). A walk over level 0's cells, each marked with
  // the finest level whose weight reaches into it.
  int stepLevel(const Vec3& r, const Vec3& dir, double reach) const;
  // Straight-line distance from r along unit dir through quiet level-0
  // cells only: cells where every coefficient of every level that a lookup
  // there can touch is within kQuietTolerance of ambient (the uniform
  // medium's test), so n is ambient and its gradient 0 there, blends
  // included. 0 if r's cell is not quiet, INFINITY if the run leaves the box.
  // The trace crosses such runs straight (Trace.h's HasQuietRegions).
  double quietDistance(const Vec3& r, const Vec3& dir) const;
  double quietFraction() const; // share of level-0 cells marked quiet
  static constexpr double kQuietTolerance = 1e-10;
  double deflectionBound(int axis) const;
  // deflectionBound's parts: per slab of the finest level's cells across
  // `axis` (the whole domain's), the largest |dn/dx_a| (3 per slab) that the
  // coefficients of the owned cells allow; `lowest` their least coefficient.
  // The pieces' maxima (and least `lowest`) are the whole's, which
  // boundOfSlabs turns into its bound.
  std::vector<double> deflectionSlabs(int axis, double& lowest) const;
  double boundOfSlabs(int axis, const std::vector<double>& slabs, double lowest) const;
  // Per level, the largest |n - s_(l-1)| over its owned samples in the
  // blend band (the bounds' blend term); a piece's must be set to the
  // whole's (the pieces' maxima) before its bounds are asked for.
  const std::vector<double>& residuals() const { return residual_; }
  void setResiduals(const std::vector<double>& r);
  // deflectionBound column by column (DeflectionColumns.h): tiles of level-0
  // cells across `axis`, a layer per level-0 cell along it, so that a zoomed
  // window launches only the light that can reach it. A piece's over its
  // owned cells (the others' 0): the pieces' maxima are the whole's.
  DeflectionColumns deflectionColumns(int axis) const;
  // A weight w of level `level` (>= 1) and its gradient (1/m) at p; exposed
  // for the tests.
  double weight(int level, const Vec3& p, Vec3* grad = nullptr) const;
  double finestSpacing() const { return levels_.back().h.x; }
  std::size_t storageBytes() const;
  int levelCount() const { return int(levels_.size()); }
  // A C0 blend (w a step at the eroded data's edge), for the tests to show
  // that they see one.
  void setStepBlendForTesting(bool on) { stepBlend_ = on; }
  // Steps on the finest level's knots everywhere, for the tests to compare.
  void setFinestStepsForTesting(bool on) { finestSteps_ = on; }
  // Steps through the quiet cells too, for the tests to compare.
  void setQuietSkippingForTesting(bool on) { skipQuiet_ = on; }

private:
  // An interval of cells per axis where a level's eroded indicator is 1; a
  // bound of +-kOpen stands for "to the domain's face and past it".
  struct CellBox {
    std::array<long, 3> lo, hi; // [lo, hi)
  };
  static constexpr long kOpen = 1L << 40;
  // One level's spline over a box of its cells (a cluster of its data boxes
  // grown by kGhostCells): coefficients of n - ambient, padded by 2 only on
  // sides at the domain's faces (elsewhere nothing looks them up).
  struct Patch {
    std::array<long, 3> first;  // level cell index of coefficient (0, 0, 0)
    std::array<long, 3> dims;   // coefficients per axis
    std::array<long, 3> lo, hi; // cells the patch spans (its lookups' pieces)
    std::vector<float> coeff;
    std::vector<CellBox> inner; // the eroded indicator as disjoint boxes
  };
  struct Level {
    Vec3 h, invh;
    std::vector<Patch> patches;
  };

  // The B-spline weights at u's taps, per axis: one set for a level's spline
  // and its weight.
  struct Taps;
  MediumSample composite(int level, const Vec3& p) const;
  // s_l at p (n - ambient) if p lies in a patch of level l; false otherwise.
  bool spline(const Level& lv, const Patch& patch, const Taps& t, MediumSample& s) const;
  const Patch* patchAt(const Level& lv, const Vec3& u) const;
  double weightAt(const Patch& patch, const Vec3& u, const Taps& t, Vec3& gradU) const;
  void buildLevel(int l, const LevelHierarchy& h);
  void markStepLevels();
  void markQuietCells();
  // The region's level-0 cells as a lattice (the per-cell marks'), and
  // whether a coefficient at `knot` of `level` is the owned cells' (pads at
  // the domain's faces go with the face cells).
  Lattice regionCells() const;
  bool ownsKnot(int level, const std::array<long, 3>& knot) const;
  // Merges each coefficient's v (patch p of level l, as its coefficients)
  // into every level-0 cell (cells, x fastest) whose lookups tap it.
  template <class T, class Merge>
  void spreadOntoCells(int l, const Patch& p, const std::vector<T>& v, std::vector<T>& cells,
                       Merge merge) const;

  std::vector<Level> levels_;
  Box box_;   // the region's
  Box whole_; // the domain's
  Vec3 origin_;
  std::array<long, 3> cells0_{0, 0, 0};
  // The level-0 cells the medium spans (its region: the whole domain, or a
  // piece's) and those it owns, [lo, hi) each.
  std::array<long, 3> regionLo_{0, 0, 0}, regionHi_{0, 0, 0};
  std::array<long, 3> ownedLo_{0, 0, 0}, ownedHi_{0, 0, 0};
  int ratio_ = 2;
  double ambient_ = 1.0;
  bool stepBlend_ = false;
  LineEnd faceEnd_ = LineEnd::MirrorHalfSample;
  bool finestSteps_ = false;
  // Per level-0 cell of the region (x fastest): the finest level whose
  // weight is > 0 in it.
  std::vector<std::uint8_t> stepLevel_;
  // Per level-0 cell of the region (x fastest): 1 if quiet; empty if no cell is.
  std::vector<std::uint8_t> quiet_;
  bool skipQuiet_ = true;
  // Per level: the largest |n - s_(l-1)| over its own samples, for the bound.
  std::vector<double> residual_;
};

// Cubic B-spline coefficients of one line of n >= 4 samples: c[0 .. n + 3]
// for knots -2 .. n + 1. An ExactCubic end closes the line by a vanishing
// fourth difference of the coefficients (a cubic's coefficients are a cubic);
// a MirrorHalfSample end mirrors them about the face half a knot out; a
// Linear end makes their second difference vanish past the end (c[0] = f[0]).
// In a form of limited reach (LevelCoefficients.cpp): a coefficient depends
// only on the samples within kLevelCoefficientReach of it and on a line end
// within that reach, so that a piece of the line that holds
// kLevelCoefficientCells more samples on a side than it looks up gives the
// whole line's coefficients there to the bit, whatever it does at its cut.
void exactCubicCoefficients(const double* f, long n, double* c, LineEnd lo = LineEnd::ExactCubic,
                            LineEnd hi = LineEnd::ExactCubic);
inline constexpr int kLevelCoefficientReach = 28; // the double direct prefilter's
inline constexpr int kLevelCoefficientCells = kLevelCoefficientReach + 3;
// The same on `lines` interleaved lines in place: c[(i + 2) lines + b] is
// knot i of line b, the samples at knots 0 .. n - 1 on entry.
void exactCubicLines(double* c, long n, long lines, LineEnd lo, LineEnd hi);
// Coefficients of an x-fastest volume of samples (n per axis), axis by axis:
// dims grow by 4 along every axis (knots -2 .. n + 1); each axis's ends as
// given.
std::vector<double> exactCubicVolume(const std::vector<double>& f, const std::array<long, 3>& n,
                                     const std::array<LineEnd, 3>& lo,
                                     const std::array<LineEnd, 3>& hi);

} // namespace schlieren
