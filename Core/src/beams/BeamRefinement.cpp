#include "schlieren/beams/BeamRefinement.h"
#include "support/Describe.h"

#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace schlieren {

void BeamRefinementSettings::validate() const {
  std::ostringstream s;
  if (!(std::isfinite(tolerance) && tolerance > 0))
    s << "refinement tolerance (RefinementTolerance) must be finite and > 0, got "
      << detail::formatValue(tolerance);
  else if (maxLevels < 0 || maxLevels > kMaxRefinementLevels)
    s << "refinement levels (MaxRefinementLevels) must be 0 .. " << kMaxRefinementLevels << ", got "
      << maxLevels;
  if (!s.str().empty()) throw InvalidInput(s.str());
}

namespace {

// The beams across each edge of an unrefined lattice mesh (layBeamMesh's
// zipped row pairs), from its structure: along a strip a beam's diagonal
// edges meet the beams before and after it, and a row edge (v, v + 1) meets
// the beam on its other side, found by one pass over the strips. False (and
// `across` left as it was) unless every beam is where the zip puts it.
bool latticeNeighbours(const BeamMesh& m, std::vector<std::array<std::uint32_t, 3>>& across) {
  constexpr std::uint32_t none = BeamRefiner::kNone;
  const BeamLattice& l = m.lattice;
  const std::size_t nv = m.u.size();
  if (l.rows < 2 || l.vertices() != nv || m.triangles.size() != (l.rows - 1) * (2 * l.columns + 1))
    return false;
  // The beam over (above) and under (below) each row edge (v, v + 1).
  std::vector<std::uint32_t> over(nv, none), under(nv, none);
  std::size_t t = 0;
  for (std::size_t j = 0; j + 1 < l.rows; ++j) {
    std::uint32_t a = std::uint32_t(l.rowStart(j)), b = std::uint32_t(l.rowStart(j + 1));
    const std::uint32_t aEnd = b - 1, bEnd = std::uint32_t(l.rowStart(j + 2) - 1);
    const std::size_t strip = t;
    while (a < aEnd || b < bEnd) {
      const auto& q = m.triangles[t];
      if (q[0] != a) return false;
      if (q[1] == a + 1 && q[2] == b && a < aEnd)
        over[a++] = std::uint32_t(t);
      else if (q[1] == b + 1 && q[2] == b && b < bEnd)
        under[b++] = std::uint32_t(t);
      else
        return false;
      ++t;
    }
    if (t - strip != 2 * l.columns + 1) return false;
  }
  // Strips end on the rim: the first beam's edge (b, a) and the last's next.
  std::size_t stripStart = 0;
  for (std::size_t j = 0; j + 1 < l.rows; ++j) {
    const std::size_t end = stripStart + 2 * l.columns + 1;
    for (t = stripStart; t < end; ++t) {
      const auto& q = m.triangles[t];
      const std::uint32_t prev = t > stripStart ? std::uint32_t(t - 1) : none;
      const std::uint32_t next = t + 1 < end ? std::uint32_t(t + 1) : none;
      if (q[1] == q[0] + 1) // (a, a + 1, b): its row edge first
        across[t] = {under[q[0]], next, prev};
      else // (a, b + 1, b): its row edge second
        across[t] = {next, over[q[2]], prev};
    }
    stripStart = end;
  }
  return true;
}

} // namespace

BeamRefiner::BeamRefiner(BeamMesh& mesh, ProgressObserver* progress) : mesh_(&mesh) {
  const std::size_t nt = mesh.triangles.size(), nv = mesh.u.size();
  depth_.assign(nt, 0);
  target_.assign(nt, 0);
  edge_.assign(nt, 0);
  across_.assign(nt, {kNone, kNone, kNone});
  const bool lattice = fromLattice_ = latticeNeighbours(mesh, across_);
  // Otherwise the beams at each vertex, in beam order (a counting sort): an
  // edge's other beam is the one at its first vertex that also holds its second.
  std::vector<std::size_t> first;
  std::vector<std::uint32_t> at;
  if (!lattice) {
    first.assign(nv + 1, 0);
    for (const auto& q : mesh.triangles)
      for (std::uint32_t a : q)
        ++first[a + 1];
    for (std::size_t i = 0; i < nv; ++i)
      first[i + 1] += first[i];
    at.resize(3 * nt);
    std::vector<std::size_t> next(first.begin(), first.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (std::uint32_t a : mesh.triangles[t])
        at[next[a]++] = std::uint32_t(t);
  }
  // Each beam's refinement edge: the lattice's row edge, which the beam
  // across it shares as its own (a compatible labelling, so closure never
  // bisects a beam finer than the one it serves); else the longest. The
  // beams keep their vertex order, so an unrefined mesh deposits as before.
  for (std::size_t t = 0; t < nt; ++t) {
    if (progress && t % kBeamMeshPoll == 0 && t > 0 && !progress->report(0.0)) {
      complete_ = false;
      return;
    }
    const auto& q = mesh.triangles[t];
    int k = -1;
    for (int e = 0; e < 3 && k < 0; ++e)
      if (mesh.v[q[e]] == mesh.v[q[(e + 1) % 3]]) k = e;
    edge_[t] = std::uint8_t(k < 0 ? longestEdge(std::uint32_t(t)) : std::uint32_t(k));
    if (lattice) continue;
    for (std::size_t e = 0; e < 3; ++e) {
      const std::uint32_t a = q[e], b = q[(e + 1) % 3];
      for (std::size_t i = first[a]; i < first[a + 1]; ++i) {
        const auto& o = mesh.triangles[at[i]];
        if (at[i] != t && (o[0] == b || o[1] == b || o[2] == b)) {
          across_[t][e] = at[i];
          break;
        }
      }
    }
  }
}

std::uint32_t BeamRefiner::longestEdge(std::uint32_t t) const {
  const auto& q = mesh_->triangles[t];
  const BeamMesh& m = *mesh_;
  std::uint32_t best = 0;
  double bestLength = -1;
  for (std::uint32_t k = 0; k < 3; ++k) {
    const std::uint32_t a = q[k], b = q[(k + 1) % 3];
    const double du = m.u[b] - m.u[a], dv = m.v[b] - m.v[a], l = du * du + dv * dv;
    if (l > bestLength) {
      best = k;
      bestLength = l;
    }
  }
  return best;
}

std::array<std::uint32_t, 3> BeamRefiner::ordered(std::uint32_t t) const {
  const auto& q = mesh_->triangles[t];
  const int k = edge_[t];
  return {q[k], q[(k + 1) % 3], q[(k + 2) % 3]};
}

std::uint32_t BeamRefiner::across(std::uint32_t t) const {
  return across_[t][edge_[t]];
}

// Newest-vertex bisection of beam (a, b, c) across its refinement edge (a, b)
// at m: children (c, a, m) and (b, c, m), each with the edge opposite m to
// refine next. Both beams on (a, b) are bisected together, so no vertex
// hangs; a neighbour that refines another edge is bisected first.
void BeamRefiner::bisect(std::uint32_t t, std::vector<std::uint32_t>& work) {
  BeamMesh& m = *mesh_;
  for (;;) {
    const std::uint32_t n = across(t);
    if (n == kNone) break;
    const auto qt = ordered(t), qn = ordered(n);
    if (qn[0] == qt[1] && qn[1] == qt[0]) break;
    bisect(n, work);
  }
  const std::uint32_t n = across(t);
  const auto q = ordered(t);
  if (m.u.size() >= (std::size_t(1) << 32) - 1) throw InvalidInput("refined beam mesh too large");
  const std::uint32_t mid = std::uint32_t(m.u.size());
  m.u.push_back(0.5 * (m.u[q[0]] + m.u[q[1]]));
  m.v.push_back(0.5 * (m.v[q[0]] + m.v[q[1]]));
  std::uint32_t seconds[2] = {kNone, kNone};
  for (std::size_t i = 0; i < 2; ++i) {
    const std::uint32_t s = i == 0 ? t : n;
    if (s == kNone) continue;
    const auto p = ordered(s);
    const std::size_t k = edge_[s];
    const std::uint32_t beyond12 = across_[s][(k + 1) % 3]; // across (p1, p2)
    const std::uint32_t beyond20 = across_[s][(k + 2) % 3]; // across (p2, p0)
    const std::uint32_t second = std::uint32_t(m.triangles.size());
    seconds[i] = second;
    changed_.push_back(s);
    changed_.push_back(second);
    m.triangles[s] = {p[2], p[0], mid};
    m.triangles.push_back({p[1], p[2], mid});
    // The children's edges from their first vertex; those along the bisected
    // edge meet the other beam's children below.
    across_[s] = {beyond20, kNone, second};
    across_.push_back({beyond12, s, kNone});
    if (beyond12 != kNone)
      for (std::uint32_t& o : across_[beyond12])
        if (o == s) o = second;
    const std::uint8_t depth = std::uint8_t(depth_[s] + 1), target = target_[s];
    depth_[s] = depth;
    depth_.push_back(depth);
    target_.push_back(target);
    edge_[s] = 0;
    edge_.push_back(0);
    work.push_back(second);
    work.push_back(s);
  }
  if (n != kNone) {
    // t's (c, a, mid) meets n's (a, c', mid) along (a, mid), t's (b, c, mid)
    // n's (c', b, mid) along (mid, b).
    across_[t][1] = seconds[1];
    across_[seconds[1]][2] = t;
    across_[seconds[0]][2] = n;
    across_[n][1] = seconds[0];
  }
}

void BeamRefiner::refine(const std::vector<char>& marked) {
  std::vector<std::uint32_t> work;
  for (std::size_t t = marked.size(); t-- > 0;)
    if (marked[t]) {
      target_[t] = std::max(target_[t], std::uint8_t(2 * (depth_[t] / 2 + 1)));
      work.push_back(std::uint32_t(t));
    }
  while (!work.empty()) {
    const std::uint32_t t = work.back();
    work.pop_back();
    if (depth_[t] < target_[t]) bisect(t, work);
  }
}

namespace {
void sortUnique(std::vector<std::uint32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}
} // namespace

std::vector<std::uint32_t> BeamRefiner::changed() const {
  std::vector<std::uint32_t> out = changed_;
  sortUnique(out);
  return out;
}

std::vector<std::uint32_t> BeamRefiner::affected() const {
  std::vector<std::uint32_t> out = changed();
  const std::size_t n = out.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t t : neighbours(out[i]))
      if (t != kNone) out.push_back(t);
  sortUnique(out);
  return out;
}

int BeamRefiner::maxLevel() const {
  int l = 0;
  for (std::size_t t = 0; t < depth_.size(); ++t)
    l = std::max(l, level(t));
  return l;
}

int BeamRefiner::maxDepth() const {
  return depth_.empty() ? 0 : *std::max_element(depth_.begin(), depth_.end());
}

namespace {

// The affine landing map of one beam: film = J source + offset.
struct BeamMap {
  double j[4] = {0, 0, 0, 0}; // row-major 2 x 2
  double filmArea2 = 0;       // twice the signed landed area
  bool landed = false;        // all vertices landed and the beam did not collapse
};

BeamMap beamMap(const BeamMesh& mesh, std::size_t t, const LandedBeams& l, double collapsed) {
  BeamMap bm;
  const auto& q = mesh.triangles[t];
  const auto& fate = *l.fate;
  if (fate[q[0]] || fate[q[1]] || fate[q[2]]) return bm;
  const Point2 &a = (*l.film)[q[0]], &b = (*l.film)[q[1]], &c = (*l.film)[q[2]];
  const double s1u = mesh.u[q[1]] - mesh.u[q[0]], s1v = mesh.v[q[1]] - mesh.v[q[0]];
  const double s2u = mesh.u[q[2]] - mesh.u[q[0]], s2v = mesh.v[q[2]] - mesh.v[q[0]];
  const double f1u = b.u - a.u, f1v = b.v - a.v, f2u = c.u - a.u, f2v = c.v - a.v;
  const double det = s1u * s2v - s2u * s1v;
  bm.filmArea2 = f1u * f2v - f2u * f1v;
  bm.landed = std::fabs(bm.filmArea2) > collapsed && det > 0;
  // J = F S^-1, F and S with the edges as columns.
  bm.j[0] = (f1u * s2v - f2u * s1v) / det;
  bm.j[1] = (f2u * s1u - f1u * s2u) / det;
  bm.j[2] = (f1v * s2v - f2v * s1v) / det;
  bm.j[3] = (f2v * s1u - f1v * s2u) / det;
  return bm;
}

} // namespace

namespace {

// Beam t's estimated error (see beamErrors) from its own map and its
// neighbours' across each edge they share.
double beamError(const BeamMesh& mesh, const BeamRefiner& refiner, const LandedBeams& l,
                 std::uint32_t t, double collapsed) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto& q = mesh.triangles[t];
  const auto& fate = *l.fate;
  if (fate[q[0]] != fate[q[1]] || fate[q[0]] != fate[q[2]]) return inf; // a fate's boundary
  if (fate[q[0]]) return 0.0;                                           // none of its light lands
  const BeamMap bm = beamMap(mesh, t, l, collapsed);
  if (!bm.landed) return inf; // collapsed to a point: a caustic
  // Per edge shared with a landed beam: the Jacobian's jump, reaching from
  // the edge's midpoint to this beam's opposite vertex, and the share's jump;
  // the largest of each.
  double stray = 0.0, jump = 0.0;
  const std::array<std::uint32_t, 3> across = refiner.neighbours(t);
  for (int k = 0; k < 3; ++k) {
    if (across[k] == BeamRefiner::kNone) continue;
    const BeamMap other = beamMap(mesh, across[k], l, collapsed);
    if (!other.landed) continue;
    if ((bm.filmArea2 > 0) != (other.filmArea2 > 0)) return inf; // a fold runs between them
    const std::uint32_t a = q[k], b = q[(k + 1) % 3], o = q[(k + 2) % 3];
    const double du = mesh.u[o] - 0.5 * (mesh.u[a] + mesh.u[b]);
    const double dv = mesh.v[o] - 0.5 * (mesh.v[a] + mesh.v[b]);
    const double ju = (other.j[0] - bm.j[0]) * du + (other.j[1] - bm.j[1]) * dv;
    const double jv = (other.j[2] - bm.j[2]) * du + (other.j[3] - bm.j[3]) * dv;
    stray = std::max(stray, 0.25 * std::sqrt(ju * ju + jv * jv));
    if (l.share) jump = std::max(jump, std::fabs((*l.share)[t] - (*l.share)[across[k]]));
  }
  const double areaSrc2 = mesh.area(t) * 2;
  const double irradiance = areaSrc2 / std::fabs(bm.filmArea2);
  const double share = l.share ? (*l.share)[t] : 1.0;
  return irradiance * (share * stray + 0.5 * jump * std::sqrt(areaSrc2)) / l.pixel;
}

} // namespace

bool updateBeamErrors(const BeamMesh& mesh, const BeamRefiner& refiner, const LandedBeams& l,
                      const std::vector<std::uint32_t>& beams, std::vector<double>& error,
                      ProgressObserver* progress) {
  const double collapsed = 2e-14 * l.pixel * l.pixel; // depositBox's point rule
  error.resize(mesh.triangles.size(), 0.0);
  for (std::size_t k = 0; k < beams.size(); ++k) {
    if (progress && k % kBeamMeshPoll == 0 && k > 0 && !progress->report(0.0)) return false;
    error[beams[k]] = beamError(mesh, refiner, l, beams[k], collapsed);
  }
  return true;
}

bool beamErrors(const BeamMesh& mesh, const BeamRefiner& refiner, const LandedBeams& l,
                ProgressObserver* progress, std::vector<double>& error) {
  std::vector<std::uint32_t> all(mesh.triangles.size());
  for (std::size_t t = 0; t < all.size(); ++t)
    all[t] = std::uint32_t(t);
  error.clear();
  return updateBeamErrors(mesh, refiner, l, all, error, progress);
}

std::vector<double> beamErrors(const BeamMesh& mesh, const BeamRefiner& refiner,
                               const LandedBeams& l) {
  std::vector<double> error;
  beamErrors(mesh, refiner, l, nullptr, error);
  return error;
}

} // namespace schlieren
