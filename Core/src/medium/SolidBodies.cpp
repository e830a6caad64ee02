#include "schlieren/medium/SolidBodies.h"

#include "schlieren/medium/QuietBricks.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace schlieren {

namespace {

// A gap whose outline along the view fills at least this share of its convex
// hull counts as convex: a rectangle or a triangle does, the sliver between a
// circle and its box (about 0.5) does not.
constexpr double kConvexShare = 0.85;
// Gaps of fewer nodes are below what the lattice resolves (a sliver where
// cells do not quite meet): gas, whatever the rule.
constexpr std::size_t kMinBodyNodes = 8;
constexpr std::size_t kBrick = 4; // lattice cells per brick edge

struct Gap {
  std::vector<std::size_t> nodes;
  bool touchesSide = false;
};

double cross(const std::array<double, 2>& o, const std::array<double, 2>& a,
             const std::array<double, 2>& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Area of the convex hull of points (Andrew's monotone chain).
double hullArea(std::vector<std::array<double, 2>> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return 0.0;
  std::vector<std::array<double, 2>> h(2 * p.size());
  std::size_t k = 0;
  for (const auto& q : p) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], q) <= 0)
      --k;
    h[k++] = q;
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0)
      --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  double area = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto& a = h[i];
    const auto& b = h[(i + 1) % h.size()];
    area += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * std::fabs(area);
}

// The share of its convex hull that the gap's outline along `view` fills,
// each projected node a unit square.
double convexShare(const Gap& gap, const Lattice& nodes, int view) {
  const int u = (view + 1) % 3, v = (view + 2) % 3;
  std::vector<std::pair<std::size_t, std::size_t>> cells;
  cells.reserve(gap.nodes.size());
  for (std::size_t q : gap.nodes) {
    const auto ijk = nodes.ijk(q);
    cells.push_back({ijk[std::size_t(u)], ijk[std::size_t(v)]});
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  std::vector<std::array<double, 2>> corners;
  for (const auto& c : cells)
    for (int du = 0; du < 2; ++du)
      for (int dv = 0; dv < 2; ++dv)
        corners.push_back({double(c.first) - 0.5 + du, double(c.second) - 0.5 + dv});
  const double hull = hullArea(std::move(corners));
  return hull > 0 ? double(cells.size()) / hull : 1.0;
}

// The connected (6-neighbour) gaps, in the order of their first node.
std::vector<Gap> findGaps(const Lattice& nodes, const std::vector<std::uint8_t>& covered,
                          int view) {
  std::vector<Gap> gaps;
  std::vector<std::uint8_t> seen(covered.size(), 0);
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < covered.size(); ++start) {
    if (covered[start] || seen[start]) continue;
    Gap gap;
    seen[start] = 1;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t q = stack.back();
      stack.pop_back();
      gap.nodes.push_back(q);
      const auto ijk = nodes.ijk(q);
      for (int a = 0; a < 3; ++a) {
        const std::size_t i = ijk[std::size_t(a)], last = nodes.dims[std::size_t(a)] - 1;
        if (a != view && (i == 0 || i == last)) gap.touchesSide = true;
        const std::size_t step = nodes.stride(a);
        if (i > 0 && !covered[q - step] && !seen[q - step]) {
          seen[q - step] = 1;
          stack.push_back(q - step);
        }
        if (i < last && !covered[q + step] && !seen[q + step]) {
          seen[q + step] = 1;
          stack.push_back(q + step);
        }
      }
    }
    std::sort(gap.nodes.begin(), gap.nodes.end());
    gaps.push_back(std::move(gap));
  }
  return gaps;
}

// The nodes on a body's walls (partly covered, a body's node among their 26
// neighbours) are half solid: the outline then runs through them, along a
// wall and around a corner alike (a convex corner's node, a quarter solid,
// would round the corner off by 0.39 of a lattice cell's area).
void wallOccupancy(const Lattice& nodes, const std::vector<std::uint8_t>& covered,
                   std::vector<std::uint8_t>& solid) {
  for (std::size_t q = 0; q < covered.size(); ++q) {
    if (covered[q] == 0 || covered[q] >= kCoverageFull) continue;
    const auto ijk = nodes.ijk(q);
    bool beside = false;
    for (int dk = -1; dk <= 1 && !beside; ++dk)
      for (int dj = -1; dj <= 1 && !beside; ++dj)
        for (int di = -1; di <= 1 && !beside; ++di) {
          const long at[3] = {long(ijk[0]) + di, long(ijk[1]) + dj, long(ijk[2]) + dk};
          bool inside = true;
          for (int a = 0; a < 3; ++a)
            inside = inside && at[a] >= 0 && at[a] < long(nodes.dims[std::size_t(a)]);
          // A body's own node (a wall node set here is half solid).
          beside = inside &&
                   solid[nodes.index(std::size_t(at[0]), std::size_t(at[1]), std::size_t(at[2]))] ==
                       kCoverageFull;
        }
    if (beside) solid[q] = std::uint8_t(kCoverageFull / 2);
  }
}

} // namespace

SolidClassification classifyGaps(const std::array<int, 3>& dims,
                                 const std::vector<std::uint8_t>& covered, SolidBodies rule,
                                 int viewAxis) {
  const Lattice nodes(dims);
  if (covered.size() != nodes.count())
    throw InvalidInput("solid bodies: the coverage does not match the lattice");
  SolidClassification c;
  c.solid.assign(covered.size(), 0);
  for (const Gap& gap : findGaps(nodes, covered, viewAxis)) {
    bool solid = rule == SolidBodies::AllGaps ||
                 (rule == SolidBodies::Automatic &&
                  (!gap.touchesSide || convexShare(gap, nodes, viewAxis) >= kConvexShare));
    if (gap.nodes.size() < kMinBodyNodes) solid = false;
    if (solid) {
      ++c.bodies;
      c.solidNodes += gap.nodes.size();
      for (std::size_t q : gap.nodes)
        c.solid[q] = kCoverageFull;
    } else {
      ++c.gasGaps;
      c.gasGapNodes += gap.nodes.size();
    }
  }
  if (c.bodies > 0) wallOccupancy(nodes, covered, c.solid);
  return c;
}

SolidMask::SolidMask(const UniformGrid& grid, std::vector<std::uint8_t> solid)
    : grid_(grid), nodes_(grid.dims), solid_(std::move(solid)) {
  if (solid_.size() != nodes_.count())
    throw InvalidInput("solid bodies: the mask does not match the lattice");
  for (int a = 0; a < 3; ++a)
    bricks_.dims[std::size_t(a)] = (nodes_.dims[std::size_t(a)] - 1 + kBrick - 1) / kBrick;
  clear_.assign(bricks_.count(), 1);
  for (std::size_t q = 0; q < solid_.size(); ++q) {
    if (!solid_[q]) continue;
    // A node is a corner of the cells on both sides: of the bricks on both.
    const auto ijk = nodes_.ijk(q);
    std::size_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const std::size_t i = ijk[std::size_t(a)], n = bricks_.dims[std::size_t(a)];
      lo[a] = i > 0 ? (i - 1) / kBrick : 0;
      hi[a] = std::min(n - 1, i / kBrick);
    }
    for (std::size_t k = lo[2]; k <= hi[2]; ++k)
      for (std::size_t j = lo[1]; j <= hi[1]; ++j)
        for (std::size_t i = lo[0]; i <= hi[0]; ++i)
          clear_[bricks_.index(i, j, k)] = 0;
  }
}

void SolidMask::placeInWhole(const UniformGrid& whole, const std::array<int, 3>& offset) {
  for (int a = 0; a < 3; ++a) {
    if (offset[std::size_t(a)] < 0 || offset[std::size_t(a)] % int(kBrick) != 0 ||
        whole.spacing[a] != grid_.spacing[a])
      throw InvalidInput("solid bodies: a piece's mask must start at a multiple of " +
                         std::to_string(kBrick) + " nodes of a lattice of the same spacing");
    shift_[a] = double(offset[std::size_t(a)]);
    brickShift_[a] = long(offset[std::size_t(a)]) / long(kBrick);
  }
  grid_ = whole;
}

bool SolidMask::blocks(const Vec3& p) const {
  if (solid_.empty()) return false;
  // The whole's index less an integer: exact, so the fractions are the whole's.
  const Vec3 whole = grid_.indexFromWorld(p);
  const Vec3 u{whole.x - shift_[0], whole.y - shift_[1], whole.z - shift_[2]};
  std::size_t base[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const double last = double(nodes_.dims[std::size_t(a)] - 1);
    if (!(u[a] >= 0.0 && u[a] <= last)) return false;
    const double f = std::min(std::floor(u[a]), last - 1.0);
    base[a] = std::size_t(f);
    t[a] = u[a] - f;
  }
  double occupancy = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1;
    std::size_t at[3];
    for (int a = 0; a < 3; ++a) {
      const int bit = (corner >> a) & 1;
      at[a] = base[a] + std::size_t(bit);
      w *= bit ? t[a] : 1.0 - t[a];
    }
    occupancy += w * double(solid_[nodes_.index(at[0], at[1], at[2])]);
  }
  // Past 1/2 by more than round-off: a cell whose corners are all wall
  // nodes (a slot one cell wide between two walls) stays clear.
  return occupancy > 0.5 * kCoverageFull * (1 + 1e-9);
}

double SolidMask::clearDistance(const Vec3& p, const Vec3& dir) const {
  if (solid_.empty()) return INFINITY;
  const Vec3 u = grid_.indexFromWorld(p);
  const double b = double(kBrick);
  const double at[3] = {u.x / b, u.y / b, u.z / b};
  const double d[3] = {dir.x / grid_.spacing.x / b, dir.y / grid_.spacing.y / b,
                       dir.z / grid_.spacing.z / b};
  return quietRun(at, d, bricks_, clear_.data(), brickShift_);
}

} // namespace schlieren
