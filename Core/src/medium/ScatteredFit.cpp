#include "schlieren/medium/ScatteredFit.h"

#include "schlieren/medium/Lattice.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Summation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>

namespace schlieren {

namespace {

// 1, x, y, z, x^2, y^2, z^2, xy, xz, yz, then the cubic terms.
constexpr int kTerms = 20;
constexpr int kQuadraticTerms = 10;
// The cubic terms take over from the quadratic fit as the effective number
// of samples rises from kTerms to this: one smooth step, so that nodes near
// the data's edges, where fewer samples reach, do not switch bases abruptly
// (a switch node by node drew noise into the shadowgraph).
constexpr double kCubicFullFrom = 26.0;
constexpr std::size_t kBin = 4; // lattice nodes per bin edge
// A term whose part not explained by the terms before it is below this share
// of its own weighted norm (squared) is left out: the samples do not determine it.
constexpr double kPivotFloor = 1e-6;
// Mean squared value of a term, in units of the fit's scale (twice the
// lattice spacing), below which the samples do not spread along it.
constexpr double kSpreadFloor = 1e-20;

// Wendland's C4 function of compact support (psi_{3,2}), 1 at 0, 0 from 1 on.
double wendlandC4(double q) {
  const double s = 1.0 - q, s2 = s * s;
  return s2 * s2 * s2 * (35.0 * q * q + 18.0 * q + 3.0) / 3.0;
}

// The first `terms` (kQuadraticTerms or kTerms) basis values at d.
void basis(const double d[3], double p[kTerms], int terms) {
  p[0] = 1.0;
  p[1] = d[0], p[2] = d[1], p[3] = d[2];
  p[4] = d[0] * d[0], p[5] = d[1] * d[1], p[6] = d[2] * d[2];
  p[7] = d[0] * d[1], p[8] = d[0] * d[2], p[9] = d[1] * d[2];
  if (terms <= kQuadraticTerms) return;
  p[10] = d[0] * d[0] * d[0], p[11] = d[1] * d[1] * d[1], p[12] = d[2] * d[2] * d[2];
  p[13] = d[0] * d[0] * d[1], p[14] = d[0] * d[0] * d[2], p[15] = d[1] * d[1] * d[0];
  p[16] = d[1] * d[1] * d[2], p[17] = d[2] * d[2] * d[0], p[18] = d[2] * d[2] * d[1];
  p[19] = d[0] * d[1] * d[2];
}

// How many monomials of degree <= `degree` in three variables.
constexpr int monomialCount(int degree) {
  return (degree + 1) * (degree + 2) * (degree + 3) / 6;
}
constexpr int kMoments = monomialCount(6);

// The monomials up to degree 6, by degree, each degree's x^a y^b z^c in the
// order: x times the previous degree's, then y times its x-free tail, then
// z^D (the x-free ones close every degree's block). Each after the first as
// its parent (one degree lower) times one axis.
struct MonomialSteps {
  std::array<int, kMoments> parent{}, axis{};
};
constexpr MonomialSteps monomialSteps() {
  MonomialSteps m{};
  int prev = 0, at = 1;
  for (int g = 1; g <= 6; ++g) {
    const int len = g * (g + 1) / 2; // the previous degree's count
    for (int i = 0; i < len; ++i) {
      m.parent[std::size_t(at + i)] = prev + i;
      m.axis[std::size_t(at + i)] = 0;
    }
    for (int i = 0; i < g; ++i) {
      m.parent[std::size_t(at + len + i)] = prev + len - g + i;
      m.axis[std::size_t(at + len + i)] = 1;
    }
    m.parent[std::size_t(at + len + g)] = prev + len - 1;
    m.axis[std::size_t(at + len + g)] = 2;
    prev = at;
    at += len + g + 1;
  }
  return m;
}
constexpr MonomialSteps kSteps = monomialSteps();

// Where each basis term and each product of two lies among the monomials.
struct MonomialTables {
  int basis[kTerms];
  int product[kTerms][kTerms];
};

const MonomialTables& monomialTables() {
  static const MonomialTables tables = [] {
    // Each monomial's exponents.
    std::array<std::array<int, 3>, kMoments> e{};
    for (std::size_t k = 1; k < std::size_t(kMoments); ++k) {
      e[k] = e[std::size_t(kSteps.parent[k])];
      ++e[k][std::size_t(kSteps.axis[k])];
    }
    const auto find = [&](const std::array<int, 3>& x) {
      for (int k = 0; k < kMoments; ++k)
        if (e[std::size_t(k)] == x) return k;
      return -1;
    };
    // basis()'s terms as exponents, in its order.
    const int terms[kTerms][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 0, 0},
                                  {0, 2, 0}, {0, 0, 2}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1},
                                  {3, 0, 0}, {0, 3, 0}, {0, 0, 3}, {2, 1, 0}, {2, 0, 1},
                                  {1, 2, 0}, {0, 2, 1}, {1, 0, 2}, {0, 1, 2}, {1, 1, 1}};
    MonomialTables t{};
    for (int r = 0; r < kTerms; ++r) {
      t.basis[r] = find({terms[r][0], terms[r][1], terms[r][2]});
      for (int q = 0; q < kTerms; ++q)
        t.product[r][q] =
            find({terms[r][0] + terms[q][0], terms[r][1] + terms[q][1], terms[r][2] + terms[q][2]});
    }
    return t;
  }();
  return tables;
}

// The quadratic terms of a basis in `axes` directions (10 in a volume, 6 in a plane).
constexpr int quadraticTermsIn(int axes) {
  return (axes + 1) * (axes + 2) / 2;
}

// The polynomial degree of basis term t (basis()'s order).
constexpr int termDegree(int t) {
  return t == 0 ? 0 : t < 4 ? 1 : t < kQuadraticTerms ? 2 : 3;
}

// Solves A a = b for the terms the samples determine (pivoted Cholesky on the
// unit-diagonal scaling of A, which is symmetric positive semi-definite);
// the others get 0. Only the first `dim` terms are held; `terms` (<= dim) of
// them are tried. A and b are overwritten. Always inlined into fitAt, whose
// A and b are local arrays: out of line, through pointers the compiler must
// take to alias, the degree 3 fit of a graded channel (scattered_ranks.py
// graded) took 2.5 times as long (16.0 s against 6.3 s).
[[gnu::always_inline]] inline void solveDetermined(double A[kTerms][kTerms], double b[kTerms],
                                                   double a[kTerms], int terms, int dim) {
  // A term whose values over the samples are round-off against the constant
  // term's (a direction the samples do not spread along) is left out before
  // the scaling could make it look like one.
  double scale[kTerms] = {};
  for (int i = 0; i < dim; ++i)
    scale[i] = A[i][i] > kSpreadFloor * A[0][0] ? 1.0 / std::sqrt(A[i][i]) : 0.0;
  for (int i = 0; i < dim; ++i) {
    for (int j = 0; j < dim; ++j)
      A[i][j] *= scale[i] * scale[j];
    b[i] *= scale[i];
    a[i] = 0.0;
  }
  int perm[kTerms];
  for (int i = 0; i < dim; ++i)
    perm[i] = i;
  // Symmetric swap of terms i and j (rows, columns, right side, order).
  const auto swapTerms = [&](int i, int j) {
    if (i == j) return;
    std::swap(perm[i], perm[j]);
    std::swap(b[i], b[j]);
    for (int c = 0; c < dim; ++c)
      std::swap(A[i][c], A[j][c]);
    for (int r = 0; r < dim; ++r)
      std::swap(A[r][i], A[r][j]);
  };
  // Pivots degree by degree, the largest first within each: where the
  // samples leave terms dependent (on two planes z^2 is a combination of 1
  // and z), the higher-degree one is dropped. Dropping the constant instead
  // would fit the same values at the samples but not between the planes,
  // where the nodes lie.
  int rank = 0, active = terms;
  while (rank < active) {
    int low = 3;
    for (int j = rank; j < active; ++j)
      low = std::min(low, termDegree(perm[j]));
    int best = -1;
    for (int j = rank; j < active; ++j)
      if (termDegree(perm[j]) == low && (best < 0 || A[j][j] > A[best][best])) best = j;
    if (!(A[best][best] > kPivotFloor)) {
      // None of this degree is determined: all of them out, to the end.
      for (int j = active - 1; j >= rank; --j)
        if (termDegree(perm[j]) == low) swapTerms(j, --active);
      continue;
    }
    const int k = rank;
    swapTerms(k, best);
    const double l = std::sqrt(A[k][k]);
    A[k][k] = l;
    for (int i = k + 1; i < dim; ++i)
      A[i][k] /= l;
    for (int i = k + 1; i < dim; ++i)
      for (int j = k + 1; j <= i; ++j) {
        A[i][j] -= A[i][k] * A[j][k];
        A[j][i] = A[i][j];
      }
    ++rank;
  }
  // L y = b, then L^T x = y, over the determined terms.
  double y[kTerms];
  for (int i = 0; i < rank; ++i) {
    double s = b[i];
    for (int j = 0; j < i; ++j)
      s -= A[i][j] * y[j];
    y[i] = s / A[i][i];
  }
  double x[kTerms];
  for (int i = rank - 1; i >= 0; --i) {
    double s = y[i];
    for (int j = i + 1; j < rank; ++j)
      s -= A[j][i] * x[j];
    x[i] = s / A[i][i];
  }
  for (int i = 0; i < rank; ++i)
    a[perm[i]] = x[i] * scale[perm[i]];
}

// The bins (kBin^3 nodes each) and, per bin, the samples whose support
// reaches one of its nodes, in sample order (compressed rows).
struct Bins {
  Lattice lattice;
  std::vector<std::size_t> start; // per bin, then the end
  std::vector<std::size_t> sample;
};

// Node index range [lo, hi] per axis, within `box`, that sample i's support
// box (its half-axes `reach`) covers; false if it covers none.
bool coveredNodes(const ScatteredSamples& s, std::size_t i, const double reach[3],
                  const UniformGrid& g, const NodeBox& box, long lo[3], long hi[3]) {
  for (int a = 0; a < 3; ++a) {
    const std::size_t u = std::size_t(a);
    const double p = (s.position[3 * i + u] - g.origin[a]) / g.spacing[a];
    const double r = reach[a] / g.spacing[a];
    const double first = std::ceil(p - r), last = std::floor(p + r);
    lo[a] = long(std::max(double(box.lo[u]), first));
    hi[a] = long(std::min(double(box.lo[u] + box.dims[u] - 1), last));
    if (!(first <= last) || lo[a] > hi[a]) return false;
  }
  return true;
}

// The bins over `box` (binLattice, counted from its first node) that sample
// i's support box covers, each handed to act.
template <class Act>
void forCoveredBins(const ScatteredSamples& s, std::size_t i, const double reach[3],
                    const UniformGrid& g, const NodeBox& box, const Lattice& binLattice,
                    Act&& act) {
  long lo[3], hi[3];
  if (!coveredNodes(s, i, reach, g, box, lo, hi)) return;
  for (int a = 0; a < 3; ++a) {
    lo[a] -= box.lo[std::size_t(a)];
    hi[a] -= box.lo[std::size_t(a)];
  }
  for (long k = lo[2] / long(kBin); k <= hi[2] / long(kBin); ++k)
    for (long j = lo[1] / long(kBin); j <= hi[1] / long(kBin); ++j)
      for (long b = lo[0] / long(kBin); b <= hi[0] / long(kBin); ++b)
        act(binLattice.index(std::size_t(b), std::size_t(j), std::size_t(k)));
}

Lattice binLatticeOf(const NodeBox& box) {
  Lattice bins;
  for (std::size_t a = 0; a < 3; ++a)
    bins.dims[a] = (std::size_t(box.dims[a]) + kBin - 1) / kBin;
  return bins;
}

// Bins over `box`, counted from its first node.
Bins binSamples(const ScatteredSamples& s, const std::vector<double>& reach, const UniformGrid& g,
                const NodeBox& box) {
  Bins bins;
  bins.lattice = binLatticeOf(box);
  std::vector<std::size_t> count(bins.lattice.count() + 1, 0);
  for (std::size_t i = 0; i < s.size(); ++i)
    forCoveredBins(s, i, &reach[3 * i], g, box, bins.lattice,
                   [&](std::size_t bin) { ++count[bin + 1]; });
  for (std::size_t b = 1; b < count.size(); ++b)
    count[b] += count[b - 1];
  bins.start = count;
  bins.sample.resize(count.back());
  for (std::size_t i = 0; i < s.size(); ++i)
    forCoveredBins(s, i, &reach[3 * i], g, box, bins.lattice,
                   [&](std::size_t bin) { bins.sample[count[bin]++] = i; });
  return bins;
}

// One contributing sample: its weight and offset from the node (metres).
struct Contribution {
  double w, d[3], v;
};

// The weighted sums of the monomials up to degree 2 Degree (m) and of the
// value times those up to Degree (mv), about the centroid c in units of
// scale. The samples go kLanes at a time, each lane summing its own (the
// lanes' sums then added in a fixed order), so the sums vectorise and stay
// the same bits on any number of threads or ranks.
constexpr std::size_t kLanes = 8;
template <int Degree>
void accumulateMoments(const std::vector<Contribution>& near, const double c[3], const Vec3& scale,
                       double* m, double* mv) {
  constexpr int moments = monomialCount(2 * Degree), values = monomialCount(Degree);
  alignas(64) double acc[moments][kLanes] = {}, accv[values][kLanes] = {};
  alignas(64) double p[moments][kLanes], d[3][kLanes], w[kLanes], wv[kLanes];
  const double inverse[3] = {1.0 / scale.x, 1.0 / scale.y, 1.0 / scale.z};
  for (std::size_t first = 0; first < near.size(); first += kLanes) {
    for (std::size_t l = 0; l < kLanes; ++l) {
      const bool in = first + l < near.size();
      const Contribution& n = near[in ? first + l : 0];
      for (std::size_t a = 0; a < 3; ++a)
        d[a][l] = in ? (n.d[a] - c[a]) * inverse[a] : 0.0;
      w[l] = in ? n.w : 0.0;
      wv[l] = in ? n.w * n.v : 0.0;
      p[0][l] = 1.0;
    }
    for (std::size_t l = 0; l < kLanes; ++l) {
      acc[0][l] += w[l];
      accv[0][l] += wv[l];
    }
    for (int k = 1; k < moments; ++k) {
      // Through a local row: the compiler cannot tell that the parent row
      // is another, and would not vectorise the product in place.
      const double* from = p[kSteps.parent[std::size_t(k)]];
      const double* along = d[kSteps.axis[std::size_t(k)]];
      double row[kLanes];
      for (std::size_t l = 0; l < kLanes; ++l)
        row[l] = from[l] * along[l];
      std::copy(row, row + kLanes, p[k]);
      for (std::size_t l = 0; l < kLanes; ++l)
        acc[k][l] += w[l] * row[l];
      if (k < values)
        for (std::size_t l = 0; l < kLanes; ++l)
          accv[k][l] += wv[l] * row[l];
    }
  }
  static_assert(kLanes == 8, "the lanes' sum adds 8");
  const auto lanes = [](const double* x) {
    return ((x[0] + x[1]) + (x[2] + x[3])) + ((x[4] + x[5]) + (x[6] + x[7]));
  };
  for (int k = 0; k < moments; ++k)
    m[k] = lanes(acc[k]);
  for (int k = 0; k < values; ++k)
    mv[k] = lanes(accv[k]);
}

// One bin's candidate samples, copied out in their order (axis by axis), so
// that its nodes read them in sequence rather than across the whole input.
struct BinCandidates {
  std::vector<double> position[3], inverseReach[3], value;
  std::vector<double> q2; // per candidate, for the node at hand

  void gather(const ScatteredSamples& s, const std::vector<double>& inverse,
              const std::size_t* first, const std::size_t* last) {
    const std::size_t count = std::size_t(last - first);
    for (std::size_t a = 0; a < 3; ++a) {
      position[a].resize(count);
      inverseReach[a].resize(count);
    }
    value.resize(count);
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t i = first[j];
      for (std::size_t a = 0; a < 3; ++a) {
        position[a][j] = s.position[3 * i + a];
        inverseReach[a][j] = inverse[3 * i + a];
      }
      value[j] = s.value[i];
    }
  }
};

// The fit at node x from the bin's candidate samples; NaN if none reaches.
// `reduced` is set where the basis fell below the quadratics.
double fitAt(BinCandidates& bin, int degree, const Vec3& x, const Vec3& scale, double reference,
             std::vector<Contribution>& near, bool& reduced) {
  near.clear();
  const std::size_t candidates = bin.value.size();
  // Every candidate's distance first, in a loop that vectorises; the few
  // within reach then weigh in, in the samples' order.
  bin.q2.resize(candidates);
  for (std::size_t j = 0; j < candidates; ++j) {
    double q2 = 0;
    for (std::size_t a = 0; a < 3; ++a) {
      const double u = (bin.position[a][j] - x[a]) * bin.inverseReach[a][j];
      q2 += u * u;
    }
    bin.q2[j] = q2;
  }
  double wsum = 0, c[3] = {0, 0, 0};
  for (std::size_t j = 0; j < candidates; ++j) {
    if (!(bin.q2[j] < 1.0)) continue;
    const double w = wendlandC4(std::sqrt(bin.q2[j]));
    const double d[3] = {bin.position[0][j] - x[0], bin.position[1][j] - x[1],
                         bin.position[2][j] - x[2]};
    near.push_back({w, {d[0], d[1], d[2]}, bin.value[j] - reference});
    wsum += w;
    for (int a = 0; a < 3; ++a)
      c[a] += w * d[a];
  }
  if (near.empty() || !(wsum > 0)) return std::nan("");
  for (double& ca : c)
    ca /= wsum;
  // Few samples (at the data's edges and corners) cannot hold a quadratic
  // steady: the basis shrinks to the linear or the constant terms where the
  // effective number of samples, (sum w)^2 / sum w^2, is below the number of
  // terms (with kFitNeighbours samples in reach, an interior node's count
  // about 17; about 35 with kCubicFitNeighbours).
  double w2 = 0;
  for (const Contribution& n : near)
    w2 += n.w * n.w;
  const double effective = wsum * wsum / w2;
  const bool cubic = degree == 3 && effective > kTerms;
  const int built = cubic ? kTerms : kQuadraticTerms;
  // Moments about the weighted centroid, in units of `scale`: A[r][q] is the
  // weighted sum of the monomial p_r p_q, so the sums of every monomial up to
  // twice the basis' degree (35 or 84 of them) give A whole, at far fewer
  // operations than its 55 or 210 products per sample.
  double m[kMoments], mv[kTerms], p[kTerms];
  if (cubic)
    accumulateMoments<3>(near, c, scale, m, mv);
  else
    accumulateMoments<2>(near, c, scale, m, mv);
  const MonomialTables& tables = monomialTables();
  double A[kTerms][kTerms], b[kTerms];
  for (int r = 0; r < built; ++r) {
    b[r] = mv[tables.basis[r]];
    for (int q = 0; q < built; ++q)
      A[r][q] = m[tables.product[r][q]];
  }
  // The directions the samples spread along (all but one for a 2D mesh
  // extruded one cell thick) set how many terms each basis really has.
  int spread = 0;
  for (int a = 1; a <= 3; ++a)
    if (A[a][a] > kSpreadFloor * A[0][0]) ++spread;
  const double quadraticTerms = quadraticTermsIn(spread), linearTerms = spread + 1;
  const int terms = effective >= quadraticTerms ? kQuadraticTerms
                    : effective >= linearTerms  ? 4
                                                : 1;
  reduced = terms < kQuadraticTerms;
  // The node sits at -centroid from the centroid.
  const double at[3] = {-c[0] / scale.x, -c[1] / scale.y, -c[2] / scale.z};
  basis(at, p, built);
  // The quadratic solve reads only the leading kQuadraticTerms block (on a
  // copy where the cubic one follows on the whole).
  const auto solved = [&](int count, int dim, bool keep) {
    double copyA[kTerms][kTerms], copyB[kTerms], a[kTerms] = {};
    if (keep) {
      for (int r = 0; r < dim; ++r)
        std::copy(A[r], A[r] + dim, copyA[r]);
      std::copy(b, b + dim, copyB);
    }
    solveDetermined(keep ? copyA : A, keep ? copyB : b, a, count, dim);
    double v = 0;
    for (int r = 0; r < dim; ++r)
      v += a[r] * p[r];
    return v;
  };
  double v = solved(terms, kQuadraticTerms, cubic);
  if (cubic && spread == 3) {
    const double t = std::min(1.0, (effective - kTerms) / (kCubicFullFrom - kTerms));
    const double smooth = t * t * (3.0 - 2.0 * t);
    v += smooth * (solved(kTerms, kTerms, false) - v);
  }
  return v + reference;
}

// A polynomial's coefficients, lowest power first.
using Polynomial = std::vector<double>;

Polynomial times(const Polynomial& a, const Polynomial& b) {
  Polynomial c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      c[i + j] += a[i] * b[j];
  return c;
}

// The antiderivative that is 0 at 0.
Polynomial integral(const Polynomial& a) {
  Polynomial c(a.size() + 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    c[i + 1] = a[i] / double(i + 1);
  return c;
}

double valueAt(const Polynomial& a, double x) {
  double v = 0;
  for (std::size_t i = a.size(); i-- > 0;)
    v = v * x + a[i];
  return v;
}

// The Wendland weights' effective count, (sum w)^2 / sum w^2, over samples
// filling the part |u_z| <= t of the unit ball (a support that data of
// thickness 2t half-axes clips, about its middle), as a share of the whole
// ball's; and the whole ball's per unit density. From the exact integrals of
// the weight's polynomial: over the clipped ball, int h(|u|) du =
// 4 pi (P(1) t - Q(t)), P the antiderivative of s h(s), Q that of P.
class ClippedCount {
public:
  ClippedCount() {
    Polynomial w = {1.0};
    for (int k = 0; k < 6; ++k)
      w = times(w, {1.0, -1.0});
    w = times(w, {1.0, 6.0, 35.0 / 3.0});
    for (int m = 0; m < 2; ++m) {
      p_[m] = integral(times(m == 0 ? w : times(w, w), {0.0, 1.0}));
      q_[m] = integral(p_[m]);
    }
    whole_ = effective(1.0);
    // The share tabulated (linear between entries, continuous): a reach is
    // sized per sample, and the polynomials cost too much there.
    for (std::size_t i = 1; i <= kTable; ++i)
      table_[i] = effective(double(i) / kTable) / whole_;
  }
  // Per unit density in the unit ball (0.5524).
  double ball() const { return whole_; }
  double share(double t) const {
    if (!(t < 1.0)) return 1.0;
    const double x = t * kTable;
    const std::size_t i = std::size_t(x);
    return table_[i] + (x - double(i)) * (table_[i + 1] - table_[i]);
  }

private:
  static constexpr std::size_t kTable = 1024;
  double clipped(int m, double t) const {
    return 4.0 * kPi * (valueAt(p_[m], 1.0) * t - valueAt(q_[m], t));
  }
  double effective(double t) const {
    const double s1 = clipped(0, t);
    return s1 * s1 / clipped(1, t);
  }
  Polynomial p_[2], q_[2];
  double whole_ = 0;
  std::array<double, kTable + 1> table_{};
};

// The reach factor (in the sample's sides `e`) for data of `thickness` per
// axis that clips the support f e of a volume's sample: the factor whose
// effective count within the data is the volume's at f, times the share of
// the quadratic terms the samples can fix (none along a flat axis).
// `boxPerVolume`: the sides' box over the sample's volume. Two clipped axes
// take the product of their shares (an approximation; exact for one).
// Between 1 and `most`.
double thinDataReach(const ScatteredSamples& s, const double e[3], double boxPerVolume, double f,
                     double most) {
  static const ClippedCount counts;
  const double* thickness = s.thickness.data();
  const int dims = 3 - int(std::count(s.flat.begin(), s.flat.end(), true));
  const double target =
      counts.ball() * f * f * f * boxPerVolume * quadraticTermsIn(dims) / kQuadraticTerms;
  const auto effective = [&](double x) {
    double c = counts.ball() * x * x * x * boxPerVolume;
    for (std::size_t a = 0; a < 3; ++a)
      c *= counts.share(thickness[a] / (2.0 * x * e[a]));
    return c;
  };
  // The count rises with the reach: false position on [1, most], each end's
  // value halved when the other end moved twice running (Illinois), to a
  // relative 1e-12 (about 8 steps).
  double lo = 1.0, hi = most, below = effective(lo) - target, above = effective(hi) - target;
  if (!(above > 0)) return hi;
  if (!(below < 0)) return lo;
  int last = 0;
  for (int it = 0; it < 100 && hi - lo > 1e-12 * hi; ++it) {
    const double x = (lo * above - hi * below) / (above - below);
    const double g = effective(x) - target;
    if (std::fabs(g) <= 1e-14 * target) return x;
    if (g < 0) {
      lo = x, below = g;
      if (last < 0) above *= 0.5;
      last = -1;
    } else {
      hi = x, above = g;
      if (last > 0) below *= 0.5;
      last = 1;
    }
  }
  return hi;
}

} // namespace

void ScatteredSamples::validate() const {
  const std::size_t n = value.size();
  if (n == 0) throw InvalidInput("no samples to reconstruct the field from");
  for (double t : thickness)
    if (!(t > 0)) throw InvalidInput("scattered samples: the data's thickness is not positive");
  if (position.size() != 3 * n || extent.size() != 3 * n || volume.size() != n)
    throw InvalidInput("scattered samples: positions, extents, volumes and values differ in count");
  for (std::size_t i = 0; i < n; ++i) {
    bool ok = std::isfinite(value[i]) && volume[i] > 0 && std::isfinite(volume[i]);
    for (int a = 0; a < 3; ++a) {
      ok = ok && std::isfinite(position[3 * i + std::size_t(a)]) &&
           extent[3 * i + std::size_t(a)] > 0 && std::isfinite(extent[3 * i + std::size_t(a)]);
    }
    if (!ok) {
      std::ostringstream m;
      m << "sample " << i
        << " has a non-finite position or value, or a cell of no extent or volume "
        << "(a degenerate cell)";
      throw InvalidInput(m.str());
    }
  }
}

void ScatteredSamples::setShape(const Box& bounds, const double lo[3], const double hi[3]) {
  thickness = {bounds.hi.x - bounds.lo.x, bounds.hi.y - bounds.lo.y, bounds.hi.z - bounds.lo.z};
  for (std::size_t a = 0; a < 3; ++a)
    flat[a] = hi[a] - lo[a] < 0.1 * thickness[a];
}

void positionExtremes(const ScatteredSamples& s, double lo[3], double hi[3]) {
  for (std::size_t a = 0; a < 3; ++a) {
    lo[a] = ScatteredSamples::kUnbounded;
    hi[a] = -ScatteredSamples::kUnbounded;
  }
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], s.position[3 * i + a]);
      hi[a] = std::max(hi[a], s.position[3 * i + a]);
    }
}

double typicalSampleSpacing(const ScatteredSamples& s) {
  std::vector<double> length(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double* e = &s.extent[3 * i];
    length[i] = std::sqrt(s.volume[i] / std::max({e[0], e[1], e[2]}));
  }
  if (length.empty()) return 0.0;
  std::nth_element(length.begin(), length.begin() + long(length.size() / 2), length.end());
  return length[length.size() / 2];
}

void sampleReach(const ScatteredSamples& s, std::size_t i, double reach[3]) {
  const double* e = &s.extent[3 * i];
  // The ellipsoid k e holds kFitNeighbours samples of this one's volume.
  constexpr double kBall = 4.0 / 3.0 * kPi;
  const double held = s.fitDegree() == 3 ? kCubicFitNeighbours : kFitNeighbours;
  const double box = e[0] * e[1] * e[2];
  const double k = std::cbrt(held * s.volume[i] / (kBall * box));
  // The reach stays within a few of the cell's own sides (wider for the
  // cubic fit, which needs twice the samples), so a sliver's reach does not
  // run across the mesh.
  const double cap = s.fitDegree() == 3 ? 6.0 : 3.0;
  double f = std::min(cap, std::max(1.0, k));
  bool clipped = false;
  for (std::size_t a = 0; a < 3; ++a)
    clipped = clipped || s.thickness[a] < 2.0 * f * e[a];
  if (clipped) f = thinDataReach(s, e, box / s.volume[i], f, 2.0 * cap);
  for (int a = 0; a < 3; ++a)
    reach[a] = f * e[a];
}

double fitReference(const ScatteredSamples& s) {
  ExactSum sum;
  for (double v : s.value)
    sum.add(v);
  return s.size() ? sum.value() / double(s.size()) : 0.0;
}

bool sampleCoversNodes(const ScatteredSamples& s, std::size_t i, const UniformGrid& g, long lo[3],
                       long hi[3]) {
  double reach[3];
  sampleReach(s, i, reach);
  return coveredNodes(s, i, reach, g, NodeBox{{0, 0, 0}, g.dims}, lo, hi);
}

LatticeFit fitOnLattice(const ScatteredSamples& s, const UniformGrid& g,
                        const ExecutionSettings& ex, ProgressObserver* progress) {
  s.validate();
  return fitLatticePiece(s, g, NodeBox{{0, 0, 0}, g.dims}, fitReference(s), ex, progress);
}

LatticeFit fitLatticePiece(const ScatteredSamples& s, const UniformGrid& g, const NodeBox& box,
                           double reference, const ExecutionSettings& ex,
                           ProgressObserver* progress) {
  g.validate();
  for (std::size_t a = 0; a < 3; ++a)
    if (box.dims[a] < 1 || box.lo[a] < 0 || box.lo[a] + box.dims[a] > g.dims[a])
      throw InvalidInput("a piece of the reconstruction's lattice lies outside it");
  // Each sample's reach once: the bins and the weights both read it.
  std::vector<double> reach(3 * s.size()), inverseReach(3 * s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    sampleReach(s, i, &reach[3 * i]);
    for (std::size_t a = 0; a < 3; ++a)
      inverseReach[3 * i + a] = 1.0 / reach[3 * i + a];
  }
  const Bins bins = binSamples(s, reach, g, box);
  reach = {};
  const Lattice nodes(box.dims);
  LatticeFit fit;
  fit.values.assign(nodes.count(), std::nan(""));
  fit.reached.assign(nodes.count(), 0);
  const Vec3 scale{2.0 * g.spacing.x, 2.0 * g.spacing.y, 2.0 * g.spacing.z};
  const std::size_t o[3] = {std::size_t(box.lo[0]), std::size_t(box.lo[1]), std::size_t(box.lo[2])};
  std::atomic<std::size_t> reduced{0};
  auto fitBins = [&](std::size_t b0, std::size_t b1) {
    std::size_t fewer = 0;
    std::vector<Contribution> near;
    BinCandidates candidates;
    for (std::size_t bin = b0; bin < b1; ++bin) {
      const std::size_t* first = bins.sample.data() + bins.start[bin];
      const std::size_t* last = bins.sample.data() + bins.start[bin + 1];
      if (first == last) continue;
      candidates.gather(s, inverseReach, first, last);
      const auto ijk = bins.lattice.ijk(bin);
      for (std::size_t k = ijk[2] * kBin; k < std::min(nodes.dims[2], (ijk[2] + 1) * kBin); ++k)
        for (std::size_t j = ijk[1] * kBin; j < std::min(nodes.dims[1], (ijk[1] + 1) * kBin); ++j)
          for (std::size_t i = ijk[0] * kBin; i < std::min(nodes.dims[0], (ijk[0] + 1) * kBin);
               ++i) {
            // In the whole lattice's index frame: the same node on every rank.
            const Vec3 x = g.worldFromIndex({double(i + o[0]), double(j + o[1]), double(k + o[2])});
            bool reducedHere = false;
            const double v =
                fitAt(candidates, s.fitDegree(), x, scale, reference, near, reducedHere);
            if (std::isnan(v)) continue;
            fewer += reducedHere;
            const std::size_t q = nodes.index(i, j, k);
            fit.values[q] = v;
            fit.reached[q] = reducedHere ? 2 : 1;
          }
    }
    reduced += fewer;
  };
  if (!parallelFor({0, bins.lattice.count(), 1}, ex, fitBins, progress)) return {};
  fit.unreached = std::size_t(std::count(fit.reached.begin(), fit.reached.end(), 0));
  fit.reduced = reduced.load();
  return fit;
}

std::string reducedFitWarning(double reduced, double reached, const char* what) {
  if (!(reached > 0) || !(2 * reduced > reached)) return {};
  std::ostringstream s;
  s << "the reconstruction holds only linear or constant terms at "
    << static_cast<long long>(reduced) << " of its " << static_cast<long long>(reached) << " "
    << what << " (" << int(100.0 * reduced / reached + 0.5)
    << " %): too few samples reach each node to fit the quadratics, so the film's second "
       "derivatives of n are coarse. A mesh only a few cells across does this (most of the "
       "nodes lie near its faces, where fewer samples reach): a finer mesh holds them";
  return s.str();
}

double estimatedFitBytes(const ScatteredSamples& s, const UniformGrid& g, const NodeBox& box) {
  // The bins' references to the samples, counted as binSamples makes them
  // (a support widened across thin data covers more bins than one sized for
  // a volume).
  const Lattice bins = binLatticeOf(box);
  double references = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    double reach[3];
    sampleReach(s, i, reach);
    forCoveredBins(s, i, reach, g, box, bins, [&](std::size_t) { references += 1; });
  }
  // Values and flags per node; each sample's reach and its inverse; the bins.
  const double nodes = double(box.dims[0]) * double(box.dims[1]) * double(box.dims[2]);
  return nodes * (8.0 + 1.0) + double(s.size()) * 48.0 + references * 8.0 +
         double(bins.count() + 1) * 8.0;
}

} // namespace schlieren
