#pragma once
// The steps every render is made of (included by Imager.h): the plan, the
// vertices' trace, the beams' powers and deposits, the finished image and the
// source-plane map. RenderSkeleton.h puts them in order; the modes choose.
#include "schlieren/imager/SourceMap.h"
#include "schlieren/rays/RankRecords.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/FixedFilm.h"
#include "schlieren/support/Memory.h"
#include "schlieren/support/Summation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

namespace schlieren {

namespace detail {

// Maps a sub-task's [0, 1] progress onto [begin, end] of the whole render.
class ProgressSpan : public ProgressObserver {
public:
  ProgressSpan(ProgressObserver* parent, double begin, double end)
      : parent_(parent), begin_(begin), end_(end) {}
  bool report(double f) override {
    return parent_ ? parent_->report(begin_ + f * (end_ - begin_)) : true;
  }
  void stage(const char* what) override {
    if (parent_) parent_->stage(what);
  }
  ProgressObserver* get() { return parent_ ? this : nullptr; }

private:
  ProgressObserver* parent_;
  double begin_, end_;
};

struct ViewFrame {
  int axis;
  double sign;           // +1 or -1: the light's direction along axis
  std::array<int, 2> uv; // world axes of image u, v
  double startPlane;     // where rays start: the entry face of the medium's box
  double exitPlane;      // the exit face
  double focusPlane;     // mid-plane + sign * screen distance

  Vec3 point(double u, double v, double s) const {
    double p[3];
    p[axis] = s, p[uv[0]] = u, p[uv[1]] = v;
    return {p[0], p[1], p[2]};
  }
  Vec3 direction() const {
    double d[3] = {0, 0, 0};
    d[axis] = sign;
    return {d[0], d[1], d[2]};
  }
};

inline ViewFrame viewFrame(const Box& b, const ShadowgraphConfig& c) {
  ViewFrame f;
  f.axis = c.axis;
  f.sign = c.negativeDirection ? -1.0 : 1.0;
  f.uv = imageAxes(c.axis);
  const double lo = b.lo[c.axis], hi = b.hi[c.axis];
  f.startPlane = f.sign > 0 ? lo : hi;
  f.exitPlane = f.sign > 0 ? hi : lo;
  f.focusPlane = 0.5 * (lo + hi) + f.sign * c.screenDistance;
  return f;
}

// Carries a ray straight to the plane `s` along the view axis (forwards or
// backwards: a virtual image when the plane lies inside the medium). False if
// the ray runs parallel to the plane.
inline bool toPlane(const ViewFrame& f, const Ray& r, double s, double nAmbient, Point2& out,
                    double* opl = nullptr) {
  const double wa = r.w[f.axis];
  if (!(std::fabs(wa) > 1e-9)) return false;
  const double t = (s - r.r[f.axis]) / wa;
  out = {r.r[f.uv[0]] + t * r.w[f.uv[0]], r.r[f.uv[1]] + t * r.w[f.uv[1]]};
  if (opl) *opl = r.opl + nAmbient * t;
  return std::isfinite(out.u) && std::isfinite(out.v);
}

} // namespace detail

namespace detail {

// Media that bound their deflection (deflectionBound(axis)) let the launch
// follow the largest displacement (cfg.maxDisplacement NaN); for the others it
// is 0 unless the caller sets it.
template <class M, class = void> struct BoundsDeflection : std::false_type {};
template <class M>
struct BoundsDeflection<M, std::void_t<decltype(std::declval<const M&>().deflectionBound(0))>>
    : std::true_type {};

template <class M> double largestDisplacement(const M& medium, const ShadowgraphConfig& cfg) {
  if (!std::isnan(cfg.maxDisplacement)) return cfg.maxDisplacement;
  if constexpr (BoundsDeflection<M>::value) {
    const Box b = medium.bounds();
    return displacementBound(medium.deflectionBound(cfg.axis),
                             std::fabs(b.hi[cfg.axis] - b.lo[cfg.axis]), cfg.screenDistance);
  } else {
    return 0.0;
  }
}

// Media that bound their gradients column by column (deflectionColumns(axis))
// launch only the light that can reach the window (columnLaunchWindow).
template <class M, class = void> struct BoundsColumns : std::false_type {};
template <class M>
struct BoundsColumns<M, std::void_t<decltype(std::declval<const M&>().deflectionColumns(0))>>
    : std::true_type {};

// Where to launch the beams. Tilted beams (a sampled source's directions)
// keep the whole volume's bound; a window that holds the medium's projection
// needs none.
template <class M>
std::array<double, 4> launchRegion(const M& medium, const ShadowgraphConfig& cfg,
                                   const ImageLayout& layout, int directions) {
  const Box box = medium.bounds();
  const int u = layout.axes[0], v = layout.axes[1];
  const std::array<double, 4>& w = layout.window;
  if (w[0] <= box.lo[u] && w[1] <= box.lo[v] && w[2] >= box.hi[u] && w[3] >= box.hi[v])
    return launchWindow(box, layout, 0.0, cfg.apertureMargin);
  if constexpr (BoundsColumns<M>::value) {
    if (std::isnan(cfg.maxDisplacement) && directions <= 1) {
      const DeflectionColumns columns = medium.deflectionColumns(cfg.axis);
      if (columns.layers > 0)
        return columnLaunchWindow(columns, box, layout, cfg.apertureMargin, cfg.negativeDirection);
    }
  }
  return launchWindow(box, layout, largestDisplacement(medium, cfg), cfg.apertureMargin);
}

// The film is deposited in bands of this many pixel rows.
inline constexpr int kFilmBand = 8;

// The strips of the beam lattice (between its rows j and j + 1) whose beams
// a process deposits: all of them; a distributed medium's rank its share
// (PieceTrace.h). assembleFilm then sums the films, budgets and counts of
// the ranks, exactly, so that the image is the same on any number of them.
template <class M> std::pair<std::size_t, std::size_t> beamStrips(const M&, std::size_t strips) {
  return {0, strips};
}
template <class M>
bool assembleFilm(const M&, bool done, const std::vector<FixedFilm*>&,
                  const std::vector<ExactSum*>&, const std::vector<std::size_t*>&, std::size_t,
                  std::size_t) {
  return done;
}
// Strips beyond its own that a process lays, traces and refines as its
// neighbours do, so that its own beams come out as the whole mesh's; none
// where it owns every strip.
template <class M> std::size_t beamHalo(const M&, bool /*adaptive*/, int /*levels*/) {
  return 0;
}
// Sums (exact for integers below 2^53) and maxima over the processes that
// share a render: a distributed medium's ranks (PieceTrace.h), or this one.
template <class M> void sumOverRanks(const M&, std::vector<double>&) {}
template <class M> void maxOverRanks(const M&, std::vector<double>&) {}
// The processes whose vertex rays one chunk of a trace holds at once where
// they meet (a distributed medium's ranks: all finish on the ranks at the
// exit face), so that a chunk takes their share of kVertexChunk.
template <class M> std::size_t chunkSharers(const M&) {
  return 1;
}
// The exchange over which processes share their vertex rays' results, each
// ray traced by the process owning its vertex (RenderPlan::ownsVertex) and
// sent to those whose halo holds it (a distributed medium's, PieceTrace.h);
// none where one process traces them all.
template <class M> PieceExchange* vertexSharing(const M&) {
  return nullptr;
}

// Everything a render holds fixed across its passes.
struct RenderPlan {
  ViewFrame frame;
  PixelGrid pixels;
  std::size_t bands = 0;          // film row bands
  std::array<double, 4> window;   // film rectangle (u0, v0, u1, v1)
  std::array<double, 4> launched; // the beams' rectangle on the source plane
  BeamMesh mesh;
  std::vector<double> beamArea; // A_src per beam
  double ambient = 1.0;
  TraceSettings trace;    // the config's, with the render's per-ray step limit
  bool cancelled = false; // the mesh was stopped part-laid: nothing to render
  // The source-plane rows (v) between which this process owns the beams
  // (beamStrips): a beam is owned where its centroid lies, which is inside
  // the lattice strip its first beam laid, however far it was bisected.
  double ownedLo = -HUGE_VAL, ownedHi = HUGE_VAL;

  bool ownsBeam(std::size_t t) const {
    const auto& q = mesh.triangles[t];
    const double c = (mesh.v[q[0]] + mesh.v[q[1]] + mesh.v[q[2]]) / 3.0;
    return c >= ownedLo && c < ownedHi;
  }
  // A vertex on the row between two processes' strips is the upper one's:
  // each vertex of the whole mesh is counted by one process.
  bool ownsVertex(std::size_t i) const { return mesh.v[i] >= ownedLo && mesh.v[i] < ownedHi; }

  // A film of the plan's pixels whose bound is the launched power (a pixel
  // cannot receive more light than the source sends, nor a mode's sums more
  // than a few times it).
  FixedFilm film() const {
    const double launchedPower = (launched[2] - launched[0]) * (launched[3] - launched[1]);
    return FixedFilm(std::size_t(pixels.width) * std::size_t(pixels.height), 4 * launchedPower);
  }
};

// `directions`: how often the beam mesh is traced (the sampled source's count).
// `progress` is polled while the mesh is laid (see layBeamMesh).
template <class M>
RenderPlan makePlan(const M& medium, const ShadowgraphConfig& cfg, int directions = 1,
                    ProgressObserver* progress = nullptr) {
  cfg.validate();
  RenderPlan plan;
  const Box box = medium.bounds();
  plan.frame = viewFrame(box, cfg);
  plan.ambient = medium.ambientIndex();
  const ImageLayout layout = imageLayout(box, cfg);
  plan.window = layout.window;
  PixelGrid& pg = plan.pixels;
  pg.width = cfg.width;
  pg.height = cfg.height;
  plan.bands = std::size_t((cfg.height + kFilmBand - 1) / kFilmBand);
  pg.u0 = plan.window[0];
  pg.v0 = plan.window[1];
  pg.du = layout.spacing[0];
  pg.dv = layout.spacing[1];
  pg.fillFactor = cfg.fillFactor;
  checkRenderBudget(cfg, plan.window, box, directions);
  plan.trace = cfg.trace;
  plan.trace.maxSteps = perRayStepLimit(cfg, estimateWork(cfg, plan.window, box, directions));
  // Beams wherever light can land on the film, plus a margin of undisturbed light.
  const std::array<double, 4> l = plan.launched = launchRegion(medium, cfg, layout, directions);
  checkLaunchBudget(cfg, plan.window, l, box, directions);
  // This process's strips of the lattice and a halo of them (a window of its
  // rows, from an even one); the beams outside it are other processes'.
  const double edge = std::min(pg.du, pg.dv) / cfg.beamSubdivision;
  const std::size_t rows = std::size_t(beamMeshSize(l[0], l[1], l[2], l[3], edge).rows);
  const auto own = beamStrips(medium, rows - 1);
  const std::size_t halo = beamHalo(medium, cfg.refinement.mode == BeamRefinementMode::Adaptive,
                                    cfg.refinement.maxLevels);
  std::size_t first = own.first > halo ? own.first - halo : 0;
  first -= first % 2;
  const std::size_t last = std::min(rows, std::max(own.second + 1 + halo, first + 2));
  if (own.first > 0) plan.ownedLo = latticeRowV(l[1], l[3], rows, own.first);
  if (own.second < rows - 1) plan.ownedHi = latticeRowV(l[1], l[3], rows, own.second);
  if (own.first == own.second) plan.ownedLo = plan.ownedHi = HUGE_VAL; // more ranks than strips
  plan.cancelled = !layBeamMesh(l[0], l[1], l[2], l[3], edge, progress, plan.mesh, {first, last});
  if (plan.cancelled) return plan;
  plan.beamArea.resize(plan.mesh.triangles.size());
  for (std::size_t t = 0; t < plan.beamArea.size(); ++t)
    plan.beamArea[t] = plan.mesh.area(t);
  return plan;
}

// Film coordinates beyond this (m) are not rasterised.
constexpr double kFarOnFilm = 1e100;

// What became of a vertex ray after the medium.
enum class Fate : std::uint8_t { Ok = 0, Blocked = 1, Lost = 2, Failed = 3 };

// The film's centre: film points are kept relative to it, so that clipping
// and deposits keep their precision on a volume far from the origin.
inline Point2 filmCentre(const RenderPlan& plan) {
  return {0.5 * (plan.window[0] + plan.window[2]), 0.5 * (plan.window[1] + plan.window[3])};
}

// The film's pixels in the film points' frame (see filmCentre).
inline PixelGrid centredPixels(const RenderPlan& plan) {
  const Point2 centre = filmCentre(plan);
  PixelGrid pg = plan.pixels;
  pg.u0 -= centre.u;
  pg.v0 -= centre.v;
  return pg;
}

struct VertexResult {
  std::vector<Point2> film;   // position on the focus plane (image axes), from filmCentre
  std::vector<Point2> cutoff; // position on the cutoff plane (schlieren only)
  std::vector<Fate> fate;
  bool withMap = false;    // set before the trace: fill `map`
  std::vector<double> map; // 3 per vertex: deflection u, v and OPD at the exit (see mapValues)
  // A mode's own value per vertex where it keeps one (the interferometer's
  // path difference), shared over ranks as the rest is.
  std::vector<double> phase;
};

// Deflection angles towards +u, +v and the optical path difference at the exit
// plane of a ray that left the medium, against ambient light over the same
// planes (`reference`); NaN where there is none.
inline void mapValues(const ViewFrame& f, double ambient, double reference, const Ray& r,
                      double* out) {
  const double along = f.sign * r.w[f.axis];
  out[0] = std::atan2(r.w[f.uv[0]], along);
  out[1] = std::atan2(r.w[f.uv[1]], along);
  Point2 ignored;
  double opl;
  out[2] = toPlane(f, r, f.exitPlane, ambient, ignored, &opl) ? opl - reference : std::nan("");
}

inline double ambientPath(const RenderPlan& plan) {
  return plan.ambient * std::fabs(plan.frame.exitPlane - plan.frame.startPlane);
}

// Summed exactly: the same for any order of the beams, or split of them.
struct Budget {
  ExactSum source, sensed, outside, blocked, lost, failed;
};

// Vertex i's ray, launched along `dir` from the start plane.
inline Ray vertexLaunch(const RenderPlan& plan, std::size_t i, const Vec3& dir) {
  return Ray{plan.frame.point(plan.mesh.u[i], plan.mesh.v[i], plan.frame.startPlane), dir, 0.0};
}

// Traces the beam mesh's vertices from `first` on, all launched along `dir`,
// into `rays` (one per vertex from `first`, as they leave the medium);
// returns false if cancelled.
// ownedOnly: only the vertices this process owns are traced; the others'
// rays are left StepLimit, for their owners' results (shareVertexResults).
template <class M>
bool traceExits(const M& medium, const ShadowgraphConfig& cfg, const RenderPlan& plan,
                const Vec3& dir, ProgressObserver* progress, BatchStats& stats, RayBatch& rays,
                std::size_t first = 0, std::size_t last = SIZE_MAX, bool ownedOnly = false) {
  const BeamMesh& mesh = plan.mesh;
  // The rays of a large mesh take a while to set up: polled every kCheck.
  if (progress && !progress->report(0.0)) {
    stats.cancelled = true;
    return false;
  }
  const std::size_t n = std::min(last, mesh.vertexCount());
  constexpr std::size_t kCheck = std::size_t(1) << 16;
  std::vector<std::size_t> launched;
  launched.reserve(n - first);
  for (std::size_t i = first; i < n; ++i)
    if (!ownedOnly || plan.ownsVertex(i)) launched.push_back(i);
  rays.resize(launched.size());
  for (std::size_t k = 0; k < launched.size(); ++k) {
    if (progress && k % kCheck == 0 && k > 0 && !progress->report(0.0)) {
      stats.cancelled = true;
      return false;
    }
    rays.set(k, vertexLaunch(plan, launched[k], dir));
  }
  const BatchStats st = traceBatch(medium, plan.trace, rays, cfg.execution, progress);
  if (launched.size() < n - first) {
    // One ray per vertex from `first` again, the others' left StepLimit.
    RayBatch all;
    all.resize(n - first);
    std::fill(all.status.begin(), all.status.end(), RayStatus::StepLimit);
    std::fill(all.steps.begin(), all.steps.end(), 0u);
    for (std::size_t k = 0; k < launched.size(); ++k) {
      const std::size_t j = launched[k] - first;
      all.set(j, rays.get(k));
      all.status[j] = rays.status[k];
      all.steps[j] = rays.steps[k];
    }
    rays = std::move(all);
  }
  // The vertices this process owns (the others' are counted by their owners).
  std::size_t* const counts[] = {&stats.exited, &stats.stepLimit, &stats.nonFinite, &stats.reversed,
                                 &stats.blocked};
  for (std::size_t i = first; i < n; ++i) {
    if (!plan.ownsVertex(i)) continue;
    stats.steps += rays.steps[i - first];
    ++*counts[std::size_t(rays.status[i - first])];
  }
  if (st.cancelled) {
    stats.cancelled = true;
    return false;
  }
  return true;
}

// What vertex i carries past the medium, from its exit ray (`out` sized to hold it).
template <class Classify>
void classifyExit(const RenderPlan& plan, Ray r, RayStatus status, std::size_t i, VertexResult& out,
                  const Classify& classify) {
  if (status == RayStatus::Blocked) out.fate[i] = Fate::Blocked;
  if (status != RayStatus::Exited) return;
  const Point2 centre = filmCentre(plan);
  if (out.withMap) mapValues(plan.frame, plan.ambient, ambientPath(plan), r, &out.map[3 * i]);
  Fate fate = classify(r, i, out);
  if (fate == Fate::Ok && !toPlane(plan.frame, r, plan.frame.focusPlane, plan.ambient, out.film[i]))
    fate = Fate::Failed;
  out.film[i] = {out.film[i].u - centre.u, out.film[i].v - centre.v};
  // So far off (an absurd screen distance or deflection) that the products
  // of clipping would overflow: no pixel could account for the beam.
  if (!(std::fabs(out.film[i].u) < kFarOnFilm && std::fabs(out.film[i].v) < kFarOnFilm))
    fate = Fate::Failed;
  out.fate[i] = fate;
}

// What the vertices from `first` on carry past the medium, from their exit
// rays (traceExits'); returns false if cancelled.
// `classify(ray, index, result)` sets fate, film and cutoff points.
template <class Classify>
bool classifyExits(const RenderPlan& plan, const RayBatch& rays, ProgressObserver* progress,
                   BatchStats& stats, VertexResult& out, const Classify& classify,
                   std::size_t first = 0) {
  const std::size_t n = first + rays.size();
  constexpr std::size_t kCheck = std::size_t(1) << 16;
  out.film.resize(first);
  out.cutoff.resize(first);
  out.fate.resize(first);
  out.film.resize(n, Point2{});
  out.cutoff.resize(n, Point2{});
  out.fate.resize(n, Fate::Failed);
  if (out.withMap) {
    out.map.resize(3 * first);
    out.map.resize(3 * n, std::nan(""));
  }
  // Carrying the rays on takes a while too on a large mesh: polled as the
  // trace finished (report(1)).
  for (std::size_t i = first; i < n; ++i) {
    if (progress && (i - first) % kCheck == 0 && i > first && !progress->report(1.0)) {
      stats.cancelled = true;
      return false;
    }
    classifyExit(plan, rays.get(i - first), rays.status[i - first], i, out, classify);
  }
  return true;
}

// Collective, after each process traced the vertices from `first` on that it
// owns: each sends their results to the processes whose meshes reach their
// v (its halo's rows are its neighbours' own), and takes its own halo's the
// same way, matched by the vertex's (u, v) bits; a ray traces the same from
// the same launch, so they are what it would trace. The few a process holds
// that no owner has (its window's edge, where its mesh is not the whole's)
// it traces itself. Returns false if cancelled.
template <class M, class Classify>
bool shareVertexResults(PieceExchange& ex, const M& medium, const ShadowgraphConfig& cfg,
                        const RenderPlan& plan, const Vec3& dir, VertexResult& out,
                        const Classify& classify, std::size_t first) {
  const BeamMesh& mesh = plan.mesh;
  const std::size_t n = mesh.vertexCount();
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (std::size_t i = 0; i < n; ++i)
    lo = std::min(lo, mesh.v[i]), hi = std::max(hi, mesh.v[i]);
  const std::vector<double> reach = gatherFromRanks(ex, {lo, hi});
  const std::size_t ranks = reach.size() / 2, me = std::size_t(rankIn(ex));
  constexpr std::size_t kWidth = 11; // u, v, film, cutoff, fate, map, phase
  if (!out.phase.empty()) out.phase.resize(n, 0.0);
  std::vector<std::vector<double>> parts(ranks);
  for (std::size_t i = first; i < n; ++i) {
    if (!plan.ownsVertex(i)) continue;
    for (std::size_t q = 0; q < ranks; ++q) {
      if (q == me || !(mesh.v[i] >= reach[2 * q] && mesh.v[i] <= reach[2 * q + 1])) continue;
      std::vector<double>& p = parts[q];
      const double nan = std::nan("");
      p.insert(p.end(),
               {mesh.u[i], mesh.v[i], out.film[i].u, out.film[i].v, out.cutoff[i].u,
                out.cutoff[i].v, double(out.fate[i]), out.withMap ? out.map[3 * i] : nan,
                out.withMap ? out.map[3 * i + 1] : nan, out.withMap ? out.map[3 * i + 2] : nan,
                out.phase.empty() ? 0.0 : out.phase[i]});
    }
  }
  const std::vector<double> got = sendToRanks(ex, parts);
  // This process's vertices from `first` on that others own, by their bits.
  auto bits = [](double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
  };
  std::vector<std::tuple<std::uint64_t, std::uint64_t, std::size_t>> wanted;
  for (std::size_t i = first; i < n; ++i)
    if (!plan.ownsVertex(i)) wanted.emplace_back(bits(mesh.u[i]), bits(mesh.v[i]), i);
  std::sort(wanted.begin(), wanted.end());
  std::vector<char> filled(wanted.size(), 0);
  for (std::size_t k = 0; k + kWidth <= got.size(); k += kWidth) {
    const double* r = got.data() + k;
    const auto at = std::lower_bound(wanted.begin(), wanted.end(),
                                     std::make_tuple(bits(r[0]), bits(r[1]), std::size_t(0)));
    if (at == wanted.end() || std::get<0>(*at) != bits(r[0]) || std::get<1>(*at) != bits(r[1]))
      continue; // a vertex of the owner's that this mesh does not have
    const std::size_t i = std::get<2>(*at);
    filled[std::size_t(at - wanted.begin())] = 1;
    out.film[i] = {r[2], r[3]};
    out.cutoff[i] = {r[4], r[5]};
    out.fate[i] = Fate(int(r[6]));
    if (out.withMap)
      for (int c = 0; c < 3; ++c)
        out.map[3 * i + std::size_t(c)] = r[7 + c];
    if (out.phase.empty() && r[10] != 0.0) out.phase.resize(n, 0.0);
    if (!out.phase.empty()) out.phase[i] = r[10];
  }
  std::vector<std::size_t> rest;
  for (std::size_t k = 0; k < wanted.size(); ++k)
    if (!filled[k]) rest.push_back(std::get<2>(wanted[k]));
  RayBatch rays;
  rays.resize(rest.size());
  for (std::size_t k = 0; k < rest.size(); ++k)
    rays.set(k, vertexLaunch(plan, rest[k], dir));
  // No progress of its own: the pass's trace is done, and this is usually none.
  const BatchStats st = traceBatch(medium, plan.trace, rays, cfg.execution, nullptr);
  if (st.cancelled) return false;
  for (std::size_t k = 0; k < rest.size(); ++k)
    classifyExit(plan, rays.get(k), rays.status[k], rest[k], out, classify);
  return true;
}

// Vertices traced at a time: one chunk's exit rays are held (in cache, and
// no fresh memory for each trace of a large mesh). On N ranks each takes
// chunks of 1/N of it, as many as the rank with the most, so that the rays
// in flight, and those that finish on one rank, are a chunk's, not the mesh's.
inline constexpr std::size_t kVertexChunk = std::size_t(1) << 16;

// Traces the beam mesh's vertices from `first` on (the earlier ones are in
// `out`), all launched along `dir`, in chunks; returns false if cancelled.
// `classify(ray, index, result)` sets fate, film and cutoff points.
template <class M, class Classify>
bool traceVertices(const M& medium, const ShadowgraphConfig& cfg, const RenderPlan& plan,
                   const Vec3& dir, ProgressObserver* progress, BatchStats& stats,
                   VertexResult& out, const Classify& classify, std::size_t first = 0) {
  const std::size_t n = plan.mesh.vertexCount(), count = n > first ? n - first : 0;
  const std::size_t chunk = std::max<std::size_t>(4096, kVertexChunk / chunkSharers(medium));
  out.film.reserve(n);
  out.cutoff.reserve(n);
  out.fate.reserve(n);
  if (out.withMap) out.map.reserve(3 * n);
  RayBatch rays;
  // As many chunks as the process with the most (each trace is collective
  // over a distributed medium's ranks), at least one.
  std::vector<double> chunks{double((count + chunk - 1) / chunk)};
  maxOverRanks(medium, chunks);
  PieceExchange* const sharing = vertexSharing(medium);
  for (std::size_t c = 0; c < std::max<std::size_t>(1, std::size_t(chunks[0])); ++c) {
    const std::size_t b = std::min(n, first + c * chunk), e = std::min(n, b + chunk);
    ProgressSpan part(progress, count ? double(b - first) / double(count) : 0.0,
                      count ? double(e - first) / double(count) : 1.0);
    if (!traceExits(medium, cfg, plan, dir, part.get(), stats, rays, b, e, sharing != nullptr) ||
        !classifyExits(plan, rays, part.get(), stats, out, classify, b)) {
      for (std::size_t i = e; i < n; ++i) // the later chunks are left untraced, as a batch's rest
        stats.stepLimit += plan.ownsVertex(i) ? 1 : 0;
      return false;
    }
  }
  return !sharing || shareVertexResults(*sharing, medium, cfg, plan, dir, out, classify, first);
}

// 1 if the centroid of a, b, c lies on a pixel of the film, else 0: where
// depositBox puts a beam collapsed to a point.
inline double centroidOnFilm(const PixelGrid& g, const Point2& a, const Point2& b,
                             const Point2& c) {
  const double fi = std::floor(((a.u + b.u + c.u) / 3.0 - g.u0) / g.du);
  const double fj = std::floor(((a.v + b.v + c.v) / 3.0 - g.v0) / g.dv);
  return fi >= 0 && fj >= 0 && fi < g.width && fj < g.height ? 1.0 : 0.0;
}

// A pass's share of the render's progress: tracing its vertices, then
// depositing its beams.
struct PassProgress {
  ProgressSpan trace, deposit;
  PassProgress(ProgressObserver* parent, double begin, double end)
      : trace(parent, begin, begin + 0.9 * (end - begin)),
        deposit(parent, begin + 0.9 * (end - begin), end) {}
};

// Each beam's power on the film, power[t], and the budget of what is not: beam
// t carries weight(t) x passWeight x A_src of light; the rest of its share of
// the pass is blocked. Beams with a vertex blocked, lost or failed are excluded
// whole, and the beams this process does not own (RenderPlan::ownsBeam) left
// to their owner. With a cancel check every 2^16 beams; false if cancelled.
template <class Weight>
bool beamPowers(const RenderPlan& plan, const VertexResult& vr, double passWeight,
                const Weight& weight, std::vector<double>& power, Budget& budget,
                std::size_t& folded, ProgressObserver* progress) {
  const BeamMesh& mesh = plan.mesh;
  const PixelGrid pg = centredPixels(plan);
  const Point2 centre = filmCentre(plan);
  const std::array<double, 4> win{plan.window[0] - centre.u, plan.window[1] - centre.v,
                                  plan.window[2] - centre.u, plan.window[3] - centre.v};
  const double degenerate = 1e-14 * pg.du * pg.dv; // below: a point (depositBox's rule)
  const std::size_t nt = mesh.triangles.size();
  constexpr std::size_t kCheck = std::size_t(1) << 16;
  power.assign(nt, 0.0);
  for (std::size_t t = 0; t < nt; ++t) {
    if (progress && t % kCheck == 0 && t > 0 && !progress->report(double(t) / double(nt)))
      return false;
    if (!plan.ownsBeam(t)) continue;
    const auto& q = mesh.triangles[t];
    const double p = plan.beamArea[t] * passWeight; // I_src = 1
    budget.source.add(p);
    const Fate worst = std::max({vr.fate[q[0]], vr.fate[q[1]], vr.fate[q[2]]});
    if (worst == Fate::Failed) {
      budget.failed.add(p);
      continue;
    }
    if (worst == Fate::Lost) {
      budget.lost.add(p);
      continue;
    }
    if (worst == Fate::Blocked) {
      budget.blocked.add(p);
      continue;
    }
    const double w = weight(t);
    // A passing share no double could give (cutoff points near overflow, at
    // an absurd focal length) leaves the beam unaccounted for: it failed.
    if (!(w >= 0.0 && w <= 1.0)) {
      budget.failed.add(p);
      continue;
    }
    budget.blocked.add(p * (1.0 - w));
    power[t] = p * w;
    const Point2 &a = vr.film[q[0]], &b = vr.film[q[1]], &c = vr.film[q[2]];
    const double signedA = signedArea(a, b, c), area = std::fabs(signedA);
    // Source and film share the (u, v) axes and every source beam is
    // counter-clockwise, so a clockwise beam on the film has folded over.
    if (signedA < 0) ++folded;
    // What lands off the film is measured by clipping against the film
    // rectangle, independently of the pixel deposits; a beam collapsed to a
    // point (a caustic) is on the film where its centroid is, as it is deposited.
    const double inside =
        area > degenerate
            ? std::min(1.0, overlapArea(a, b, c, win[0], win[1], win[2], win[3]) / area)
            : centroidOnFilm(pg, a, b, c);
    budget.outside.add(power[t] * (1.0 - inside));
  }
  return true;
}

// Rasterises the beams of non-zero power into fb in bands of pixel rows, the
// bands in parallel (a FixedFilm's sums do not depend on their order).
// Cancellable per band; false if cancelled.
// `deposit(t, a, b, c, rowBegin, rowEnd)` adds beam t's share to the band's rows.
template <class Deposit>
bool rasteriseWith(const ShadowgraphConfig& cfg, const RenderPlan& plan, const VertexResult& vr,
                   const std::vector<double>& power, ProgressObserver* progress,
                   const Deposit& deposit) {
  const BeamMesh& mesh = plan.mesh;
  const PixelGrid pg = centredPixels(plan);
  const double last = double(plan.bands);
  std::vector<std::vector<std::uint32_t>> binned(plan.bands);
  for (std::size_t t = 0; t < power.size(); ++t) {
    if (!(power[t] > 0)) continue;
    const auto& q = mesh.triangles[t];
    const double vmin = std::min({vr.film[q[0]].v, vr.film[q[1]].v, vr.film[q[2]].v});
    const double vmax = std::max({vr.film[q[0]].v, vr.film[q[1]].v, vr.film[q[2]].v});
    const double b0 = std::floor((vmin - pg.v0) / pg.dv / kFilmBand);
    const double b1 = std::floor((vmax - pg.v0) / pg.dv / kFilmBand);
    if (b1 < 0 || b0 >= last) continue;
    for (std::size_t b = std::size_t(std::max(0.0, b0)); b <= std::size_t(std::min(last - 1, b1));
         ++b)
      binned[b].push_back(std::uint32_t(t));
  }
  auto rasterBands = [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      const int r0 = int(b) * kFilmBand, r1 = std::min(cfg.height, r0 + kFilmBand);
      for (std::uint32_t t : binned[b]) {
        const auto& q = mesh.triangles[t];
        deposit(t, vr.film[q[0]], vr.film[q[1]], vr.film[q[2]], r0, r1);
      }
    }
  };
  return parallelFor({0, plan.bands}, cfg.execution, rasterBands, progress);
}

// Each beam's power, spread evenly over its triangle on the film.
inline bool rasterise(const ShadowgraphConfig& cfg, const RenderPlan& plan, const VertexResult& vr,
                      const std::vector<double>& power, FixedFilm& fb, ProgressObserver* progress) {
  const PixelGrid pg = centredPixels(plan);
  const double degenerate = 1e-14 * pg.du * pg.dv;
  return rasteriseWith(
      cfg, plan, vr, power, progress,
      [&](std::uint32_t t, const Point2& a, const Point2& b, const Point2& c, int r0, int r1) {
        if (cfg.sampling == Sampling::Box)
          depositBox(pg, a, b, c, power[t], fb, r0, r1, degenerate);
        else
          depositImpulse(pg, a, b, c, power[t], fb, r0, r1);
      });
}

// Deposits one pass of beams (see beamPowers and rasterise); false if cancelled.
// `keep`, if given, receives each beam's power.
template <class Weight>
bool depositPass(const ShadowgraphConfig& cfg, const RenderPlan& plan, const VertexResult& vr,
                 double passWeight, const Weight& weight, FixedFilm& fb, Budget& budget,
                 std::size_t& folded, ProgressObserver* progress,
                 std::vector<double>* keep = nullptr) {
  ProgressSpan powers(progress, 0.0, 0.5), raster(progress, 0.5, 1.0);
  std::vector<double> local;
  std::vector<double>& power = keep ? *keep : local;
  return beamPowers(plan, vr, passWeight, weight, power, budget, folded, powers.get()) &&
         rasterise(cfg, plan, vr, power, fb, raster.get());
}

// Colour framebuffers: red, green and blue power, each width x height.
using ColourBuffers = std::array<FixedFilm, 3>;

// Adds each beam's power times its colour(t) (RGB, 0 .. 1) to the colour
// framebuffers, rasterised as the irradiance is.
template <class ColourOf>
bool depositColour(const ShadowgraphConfig& cfg, const RenderPlan& plan, const VertexResult& vr,
                   const std::vector<double>& power, const ColourOf& colour, ColourBuffers& fb) {
  std::vector<std::array<double, 3>> rgb(power.size());
  for (std::size_t t = 0; t < power.size(); ++t)
    if (power[t] > 0) rgb[t] = colour(t);
  std::vector<double> channel(power.size());
  for (std::size_t c = 0; c < 3; ++c) {
    if (fb[c].empty()) fb[c] = plan.film();
    for (std::size_t t = 0; t < power.size(); ++t)
      channel[t] = power[t] > 0 ? power[t] * rgb[t][c] : 0.0;
    if (!rasterise(cfg, plan, vr, channel, fb[c], nullptr)) return false;
  }
  return true;
}

// The colour framebuffers as RGB irradiance, 3 per pixel.
inline std::vector<double> colourImage(const RenderPlan& plan, const ColourBuffers& fb) {
  const PixelGrid& pg = plan.pixels;
  const double pixelArea = pg.du * pg.dv * pg.fillFactor;
  const std::size_t n = fb[0].size();
  std::vector<double> rgb(3 * n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t c = 0; c < 3; ++c)
      rgb[3 * k + c] = fb[c].value(k) / pixelArea;
  return rgb;
}

// Image geometry, irradiance and budget from the accumulated framebuffer.
inline void finishImage(const ShadowgraphConfig& cfg, const RenderPlan& plan, const FixedFilm& fb,
                        Budget& budget, ShadowgraphImage& img) {
  const PixelGrid& pg = plan.pixels;
  img.width = cfg.width;
  img.height = cfg.height;
  img.axes = plan.frame.uv;
  img.planeCoordinate = plan.frame.focusPlane;
  img.spacing = {pg.du, pg.dv};
  img.origin = {pg.u0 + 0.5 * pg.du, pg.v0 + 0.5 * pg.dv};
  img.launched = plan.launched; // vertices and beams: assembleFilms'

  const double pixelArea = pg.du * pg.dv * pg.fillFactor; // the sensitive area
  img.irradiance.resize(fb.size());
  for (std::size_t k = 0; k < fb.size(); ++k) {
    const double sensed = fb.value(k);
    budget.sensed.add(sensed);
    img.irradiance[k] = sensed / pixelArea;
  }
  img.power = {budget.source.value(),  budget.sensed.value(), budget.outside.value(),
               budget.blocked.value(), budget.failed.value(), budget.lost.value()};
  // Pixels that sense part of their area: what reached the film is the rest
  // of the budget.
  if (pg.fillFactor < 1.0)
    img.power.sensed = img.power.source - img.power.outside - img.power.blocked - img.power.failed -
                       img.power.lost;
}

// One ray per pixel centre: deflection angles and optical path difference to
// the exit plane, against ambient light over the same planes. Each process
// traces the rows whose centres lie in its own strips (every row on one), and
// the processes' maps are summed: each pixel is one process's value.
template <class M>
bool sourceMap(const M& medium, const ShadowgraphConfig& cfg, const RenderPlan& plan,
               ProgressObserver* progress, ShadowgraphImage& img) {
  const ViewFrame& f = plan.frame;
  const std::size_t width = std::size_t(cfg.width), n = width * std::size_t(cfg.height);
  std::vector<int> rows;
  for (int j = 0; j < cfg.height; ++j) {
    const double pv = img.origin[1] + j * img.spacing[1];
    if (pv >= plan.ownedLo && pv < plan.ownedHi) rows.push_back(j);
  }
  RayBatch map;
  map.resize(rows.size() * width);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t i = 0; i < width; ++i)
      map.set(r * width + i, Ray{f.point(img.origin[0] + double(i) * img.spacing[0],
                                         img.origin[1] + rows[r] * img.spacing[1], f.startPlane),
                                 f.direction(), 0.0});
  if (traceBatch(medium, plan.trace, map, cfg.execution, progress).cancelled) return false;
  const double reference = ambientPath(plan);
  std::vector<double> v(3 * n, 0.0);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t i = 0; i < width; ++i) {
      const std::size_t q = r * width + i, k = std::size_t(rows[r]) * width + i;
      if (map.status[q] != RayStatus::Exited) { // NaN: no meaningful value
        v[3 * k] = v[3 * k + 1] = v[3 * k + 2] = std::nan("");
        continue;
      }
      mapValues(f, plan.ambient, reference, map.get(q), &v[3 * k]);
    }
  map = {};
  sumOverRanks(medium, v);
  img.deflection.resize(2 * n);
  img.opticalPathDifference.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    img.deflection[2 * k] = v[3 * k];
    img.deflection[2 * k + 1] = v[3 * k + 1];
    img.opticalPathDifference[k] = v[3 * k + 2];
  }
  return true;
}

// The map from the vertices' values (vr.map), interpolated to the pixel
// centres; smooth within the projection of the medium's `bounds`. Each
// process gives the pixels whose centres lie in its own strips (0 elsewhere),
// and the processes' maps are summed: each pixel is one process's value.
template <class M>
void interpolatedMap(const M& medium, const RenderPlan& plan, const VertexResult& vr,
                     ShadowgraphImage& img) {
  const Box bounds = medium.bounds();
  const PixelCentres px{img.origin[0],  img.origin[1], img.spacing[0],
                        img.spacing[1], img.width,     img.height};
  const std::array<int, 2>& uv = plan.frame.uv;
  const std::array<double, 4> smooth{bounds.lo[uv[0]], bounds.lo[uv[1]], bounds.hi[uv[0]],
                                     bounds.hi[uv[1]]};
  std::vector<double> v = interpolateToPixels(plan.mesh, vr.map, 3, px, smooth);
  for (int j = 0; j < img.height; ++j) {
    const double pv = px.v0 + j * px.dv;
    if (pv >= plan.ownedLo && pv < plan.ownedHi) continue;
    std::fill(v.begin() + std::ptrdiff_t(3 * std::size_t(j) * std::size_t(img.width)),
              v.begin() + std::ptrdiff_t(3 * std::size_t(j + 1) * std::size_t(img.width)), 0.0);
  }
  sumOverRanks(medium, v);
  const std::size_t n = std::size_t(img.width) * std::size_t(img.height);
  img.deflection.resize(2 * n);
  img.opticalPathDifference.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    img.deflection[2 * k] = v[3 * k];
    img.deflection[2 * k + 1] = v[3 * k + 1];
    img.opticalPathDifference[k] = v[3 * k + 2];
  }
}

// Whether this render's map comes from the film's vertex rays.
inline bool mapFromVertices(const ShadowgraphConfig& cfg) {
  return cfg.sourceMap && !cfg.sourceMapTraced;
}

// The common ending of a render: the image from the framebuffer, then the
// source-plane map unless the render was cancelled (from `vr`'s vertex values
// when it has them, else traced).
template <class M>
void finish(const M& medium, const ShadowgraphConfig& cfg, const RenderPlan& plan,
            const FixedFilm& fb, Budget& budget, bool done, ProgressObserver* progress,
            ShadowgraphImage& img, const VertexResult* vr = nullptr) {
  finishImage(cfg, plan, fb, budget, img);
  const bool traced = cfg.sourceMap && !(vr && vr->withMap);
  img.cancelled = !done || (progress && !progress->report(traced ? 0.9 : 1.0));
  std::vector<double> stop{img.cancelled ? 1.0 : 0.0}; // the map is collective: all or none
  maxOverRanks(medium, stop);
  img.cancelled = stop[0] > 0;
  if (!img.cancelled && cfg.sourceMap && !traced) interpolatedMap(medium, plan, *vr, img);
  if (!img.cancelled && traced) {
    ProgressSpan mapProgress(progress, 0.9, 1.0);
    mapProgress.stage("tracing the source-plane map");
    img.cancelled = !sourceMap(medium, cfg, plan, mapProgress.get(), img);
  }
}

// A ray in the schlieren lens frame: z along the light from the mid-plane,
// (x, y) image (u, v) relative to the film window's centre (the lens axis).
inline void lensFrame(const RenderPlan& plan, const Ray& r, Vec3& p, Vec3& d) {
  const ViewFrame& f = plan.frame;
  const double uc = 0.5 * (plan.window[0] + plan.window[2]),
               vc = 0.5 * (plan.window[1] + plan.window[3]);
  const double midPlane = 0.5 * (f.startPlane + f.exitPlane);
  p = {r.r[f.uv[0]] - uc, r.r[f.uv[1]] - vc, f.sign * (r.r[f.axis] - midPlane)};
  d = {r.w[f.uv[0]], r.w[f.uv[1]], f.sign * r.w[f.axis]};
}

} // namespace detail
} // namespace schlieren
