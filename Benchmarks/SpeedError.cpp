// Speed against error: renders a fixed set of scenes with each method family
// under a grid of settings, on one core, and writes one CSV row per run
// (speed_error.csv) and the facts the report states about the references
// (notes.md). Usage:
//   schlieren_speed_error [--out DIR] [--data demo_volume.vti] [--scenes a,b,...]
// Scenes: gaussian, gaussian512, selfoc, shock, demo, and the gradient
// comparison gaussian-gradients, shock-gradients ("gradients": both); all by default.
#include "Baselines.h"
#include "Harness.h"
#include "Scenes.h"
#include "TrilinearMedium.h"
#include "VtiReader.h"

#include "schlieren/imager/Imager.h"
#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/Spectral.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/modes/Shadowgraph.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

using namespace schlieren;
using bench::Film;
using bench::Reference;
using bench::Rendered;

namespace {

// Every timed run is single-threaded: the benchmark machine is shared.
const ExecutionSettings kOneCore{1, false, 64};

std::string num(double v, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

std::string gridName(const UniformGrid& g) {
  return std::to_string(g.dims[0]) + "x" + std::to_string(g.dims[1]) + "x" +
         std::to_string(g.dims[2]) + " points";
}

// One scene in one mode at one resolution.
struct Case {
  std::string scene, mode;
  Film film;
  double cell = 0; // step unit, m: the grid spacing
  Reference ref;
  const SchlierenSetup* setup = nullptr; // schlieren mode when set
  double nOut = 1.0;                     // index the light leaves into (straight-line law)
};

struct Harness {
  std::vector<bench::Row> rows;
  std::ostringstream notes;

  template <class F>
  void run(const Case& c, const std::string& family, const std::string& method,
           const std::string& settings, F&& render) {
    bench::Meter meter;
    const Rendered r = render();
    bench::Row row;
    row.use = meter.stop();
    row.scene = c.scene;
    row.mode = c.mode;
    row.family = family;
    row.method = method;
    row.settings = settings;
    row.width = c.film.width;
    row.height = c.film.height;
    row.steps = r.steps;
    row.rays = r.rays;
    row.err = bench::compare(r.irradiance, c.ref);
    std::fprintf(stderr, "  %-11s %-12s %-20s %-16s %7.3f s  rms %.3g  max %.3g\n", c.scene.c_str(),
                 c.mode.c_str(), family.c_str(), method.c_str(), row.use.wall, row.err.rms,
                 row.err.max);
    rows.push_back(row);
  }
};

struct BeamOptions {
  int subdivision = 2;
  double stepCells = 0.5;
  RaySystem system = RaySystem::UnitDirection;
  StepScheme scheme = StepScheme::RK4;
  bool bfec = false;
  double tolerance = 0; // adaptive steps when > 0 (rad); stepCells is then the largest step
  Sampling sampling = Sampling::Box;
  SourceModel source = SourceModel::Analytic;
  int sourceSamples = 0;
  double refinement = 0; // adaptive beams to this RefinementTolerance when > 0
  int refinementLevels = 3;
};

BeamOptions beamAt(int subdivision, double stepCells) {
  BeamOptions o;
  o.subdivision = subdivision;
  o.stepCells = stepCells;
  return o;
}

std::string label(const BeamOptions& o) {
  std::string s = "sub" + std::to_string(o.subdivision) + "_h" + num(o.stepCells);
  if (o.tolerance > 0) s += "_tol" + num(o.tolerance);
  if (o.source == SourceModel::Sampled) s += "_n" + std::to_string(o.sourceSamples);
  if (o.refinement > 0) s += "_rt" + num(o.refinement) + "_L" + std::to_string(o.refinementLevels);
  return s;
}

std::string describe(const BeamOptions& o, const Case& c, const std::string& medium) {
  std::string s = "beam subdivision " + std::to_string(o.subdivision) + "; step " +
                  num(o.stepCells) + " cell (" + num(o.stepCells * c.cell) + " m); " +
                  (o.scheme == StepScheme::RK4 ? "RK4" : "forward Euler") +
                  (o.system == RaySystem::UnitDirection ? " unit-direction" : " optical-vector") +
                  (o.bfec ? " + BFEC" : "") +
                  (o.tolerance > 0 ? ", adaptive to " + num(o.tolerance) + " rad" : "") +
                  (o.sampling == Sampling::Box ? "; box sampling" : "; impulse sampling") +
                  (o.refinement > 0 ? "; adaptive beams to " + num(o.refinement) + ", " +
                                          std::to_string(o.refinementLevels) + " levels"
                                    : "") +
                  "; " + medium;
  if (c.setup)
    s += o.source == SourceModel::Analytic
             ? "; analytic source"
             : "; sampled source, " + std::to_string(o.sourceSamples) + " directions";
  return s;
}

template <class M, class Optics>
Rendered beams(const M& medium, const Case& c, const BeamOptions& o, const Optics& optics) {
  ShadowgraphConfig cfg;
  cfg.axis = c.film.axis;
  cfg.width = c.film.width;
  cfg.height = c.film.height;
  cfg.window = c.film.window;
  cfg.screenDistance = c.film.screenDistance;
  cfg.apertureMargin = c.film.margin;
  cfg.beamSubdivision = o.subdivision;
  cfg.sampling = o.sampling;
  cfg.trace.system = o.system;
  cfg.trace.scheme = o.scheme;
  cfg.trace.bfec = o.bfec;
  cfg.trace.tolerance = o.tolerance;
  cfg.trace.stepSize = o.stepCells * c.cell;
  cfg.execution = kOneCore;
  cfg.sourceMap = false;
  if (o.refinement > 0)
    cfg.refinement = {BeamRefinementMode::Adaptive, o.refinement, o.refinementLevels};
  ShadowgraphImage img;
  if (c.setup) {
    SchlierenSetup s = *c.setup;
    s.source.model = o.source;
    if (o.sourceSamples > 0) s.source.samples = o.sourceSamples;
    img = renderSchlieren(medium, cfg, s);
  } else {
    img = renderShadowgraph(medium, cfg, nullptr, optics);
  }
  return {std::move(img.irradiance), img.vertexRays.steps,
          o.refinement > 0 ? img.tracedRays : img.vertices};
}

// Which settings each family runs at, in cells (steps) and beams per pixel edge.
struct Menu {
  std::vector<int> subdivisions{1, 2, 4};            // beam-box at step 0.5
  std::vector<double> steps{2, 1, 0.25};             // beam-box at subdivision 2
  std::vector<int> impulse{1, 2, 4};                 // impulse sampling at step 0.5
  std::vector<double> splat{1, 4, 16};               // rays per pixel, step 0.5
  std::vector<double> straight{0.5};                 // straight-line node spacing
  std::vector<double> opticalVector{1, 0.5};         // optical-vector RK4 steps
  std::vector<double> bfec{0.5};                     // RK4 + BFEC steps
  std::vector<double> euler{0.5, 0.25};              // forward Euler, with and without BFEC
  std::vector<double> adaptive{1e-5, 1e-7, 1e-9};    // RK4 tolerances (rad), largest step 4 cells
  std::vector<int> sampled{4, 16, 64};               // schlieren: source directions, subdivision 1
  std::vector<double> refinement{0.03, 0.01, 0.003}; // adaptive beams from subdivision 2, 3 levels
};

template <class M, class Optics>
void runBeams(Harness& h, const Case& c, const std::string& family, const M& medium,
              const std::string& mediumName, const std::vector<BeamOptions>& options,
              const Optics& optics) {
  for (const BeamOptions& o : options)
    h.run(c, family, label(o), describe(o, c, mediumName),
          [&] { return beams(medium, c, o, optics); });
}

template <class M, class Optics>
void runFamilies(Harness& h, const Case& c, const M& medium, const std::string& mediumName,
                 const Menu& menu, const Optics& optics) {
  std::vector<BeamOptions> box;
  for (int s : menu.subdivisions)
    box.push_back(beamAt(s, 0.5));
  for (double st : menu.steps)
    box.push_back(beamAt(2, st));
  runBeams(h, c, "beam-box", medium, mediumName, box, optics);

  std::vector<BeamOptions> refined{beamAt(1, 0.5)};
  refined.back().refinement = 0.01;
  for (double tol : menu.refinement) {
    refined.push_back(beamAt(2, 0.5));
    refined.back().refinement = tol;
  }
  runBeams(h, c, "beam-adaptive", medium, mediumName, refined, optics);

  if (!c.setup) {
    std::vector<BeamOptions> impulse, vec, bfec, euler, eulerBfec, adaptive;
    for (int s : menu.impulse) {
      impulse.push_back(beamAt(s, 0.5));
      impulse.back().sampling = Sampling::Impulse;
    }
    for (double st : menu.opticalVector) {
      vec.push_back(beamAt(2, st));
      vec.back().system = RaySystem::OpticalVector;
    }
    for (double st : menu.bfec) {
      bfec.push_back(beamAt(2, st));
      bfec.back().bfec = true;
    }
    for (double st : menu.euler) {
      euler.push_back(beamAt(2, st));
      euler.back().scheme = StepScheme::ForwardEuler;
      eulerBfec.push_back(euler.back());
      eulerBfec.back().bfec = true;
    }
    for (double tol : menu.adaptive) {
      adaptive.push_back(beamAt(2, 4));
      adaptive.back().tolerance = tol;
    }
    runBeams(h, c, "beam-impulse", medium, mediumName, impulse, optics);
    runBeams(h, c, "optical-vector-rk4", medium, mediumName, vec, optics);
    runBeams(h, c, "rk4-bfec", medium, mediumName, bfec, optics);
    runBeams(h, c, "forward-euler", medium, mediumName, euler, optics);
    runBeams(h, c, "forward-euler-bfec", medium, mediumName, eulerBfec, optics);
    runBeams(h, c, "rk4-adaptive", medium, mediumName, adaptive, optics);
  } else {
    std::vector<BeamOptions> sampled;
    for (int n : menu.sampled) {
      sampled.push_back(beamAt(1, 0.5));
      sampled.back().source = SourceModel::Sampled;
      sampled.back().sourceSamples = n;
    }
    runBeams(h, c, "sampled-source", medium, mediumName, sampled, optics);
  }

  TraceSettings ts;
  ts.stepSize = 0.5 * c.cell;
  std::uint64_t seed = 20240611;
  for (double k : menu.splat)
    h.run(c, "point-splat", "k" + num(k),
          num(k) +
              " random rays per pixel; step 0.5 cell; RK4 unit-direction; histogram "
              "deposit; " +
              mediumName + (c.setup ? "; analytic source" : ""),
          [&] { return bench::splat(medium, c.film, ts, kOneCore, k, seed++, c.setup, optics); });
  for (double st : menu.straight)
    h.run(c, "straight-line", "sub2_h" + num(st),
          "beam subdivision 2; Simpson nodes " + num(st) +
              " cell apart along the undeflected line; X = x + L eps; box sampling; " + mediumName +
              (c.setup ? "; analytic source" : ""),
          [&] { return bench::straightLine(medium, c.film, 2, st * c.cell, c.nOut, c.setup); });
}

// Reference for gridded scenes without a closed form: the beam imager at the
// finest settings of the harness.
template <class M>
Reference convergedReference(Harness& h, const Case& c, const M& medium,
                             const std::string& mediumName, const BeamOptions& finest) {
  bench::Meter meter;
  Rendered r = beams(medium, c, finest, NoOptics{});
  const bench::Usage use = meter.stop();
  Reference ref;
  ref.value = std::move(r.irradiance);
  ref.background = c.setup ? 1.0 - c.setup->cutoff.blockedFraction : 1.0;
  h.notes << "- " << c.scene << " " << c.mode << " " << c.film.width << "x" << c.film.height
          << ": reference = " << describe(finest, c, mediumName) << " (" << num(use.wall) << " s, "
          << r.steps << " steps).\n";
  return ref;
}

// --------------------------------------------------------------- scenes

// Ideal lens f2, slit image `source`, knife edge along u blocking half.
SchlierenSetup gaussianBench(double f2, double source) {
  SchlierenSetup setup;
  setup.lens.focalLength = f2;
  setup.cutoff.shape = CutoffShape::KnifeEdge;
  setup.cutoff.blockedFraction = 0.5;
  setup.source.shape = SourceShape::Slit;
  setup.source.size = source;
  return setup;
}

void gaussianScene(Harness& h, bool full512) {
  const bench::GaussianScene g;
  const bench::GaussianBump exact = g.exact();
  const UniformGrid grid = g.grid();
  const std::vector<double> n = g.samples();
  const SplineMedium<float> cubic(grid, n.data(), n.size(), 1.0);
  const bench::TrilinearMedium tri(grid, n.data(), 1.0);
  const std::string cubicName = "cubic B-spline (float) on " + gridName(grid);
  const double f2 = 1.0, source = 4e-3;

  if (!full512) {
    h.notes << "- gaussian: sigma = " << g.sigma << " m, Phi0 = " << g.Phi0
            << " m (f = sigma^2/Phi0 = " << g.sigma * g.sigma / g.Phi0 << " m), L = " << g.L
            << " m, I(0) = " << g.irradiance(0) << "; window +-" << g.halfWindow
            << " m; grid spacing sigma/" << g.cellsPerSigma << ".\n";
    h.notes << "- gaussian: the thin-law reference departs from the thick object by at most "
            << num(g.thickResidualShadowgraph(), 2) << " (shadowgraph) and "
            << num(g.thickResidualSchlieren(f2, source), 2)
            << " (schlieren) of the background irradiance over the window (rays traced "
               "through the exact medium with steps of sigma/200).\n";

    Case c{"gaussian", "shadowgraph", g.film(128, g.L), grid.spacing.x, {}, nullptr, 1.0};
    c.ref = g.shadowgraph(c.film);
    Menu menu;
    menu.impulse = {1, 2};
    menu.bfec = {1};
    menu.splat = {1, 2, 4, 8, 16};
    runFamilies(h, c, cubic, cubicName, menu, NoOptics{});
    runBeams(h, c, "trilinear", tri, "trilinear (n, central-difference grad n) on the same grid",
             {beamAt(2, 0.5), beamAt(2, 0.25)}, NoOptics{});
    runBeams(h, c, "exact-medium", exact, "exact analytic n (no grid)", {BeamOptions{}},
             NoOptics{});

    const SchlierenSetup setup = gaussianBench(f2, source);
    Case s{"gaussian", "schlieren", g.film(64, 0.0), grid.spacing.x, {}, &setup, 1.0};
    s.ref = g.schlieren(s.film, f2, source);
    Menu sm;
    sm.steps = {1};
    runFamilies(h, s, cubic, cubicName, sm, NoOptics{});
    runBeams(h, s, "trilinear", tri, "trilinear (n, central-difference grad n) on the same grid",
             {BeamOptions{}}, NoOptics{});
    h.notes << "- gaussian schlieren: ideal lens f2 = " << f2 << " m, slit image " << source
            << " m, knife edge along u blocking half (background 0.5), camera focused on the "
               "mid-plane; max f2 eps / h = "
            << num(f2 * g.Phi0 / g.sigma * std::exp(-0.5) / source) << " (no saturation).\n";
    return;
  }

  // The 1 % comparison at 512^2: the default, a cheap beam setting, and point
  // rays at 1 ray per pixel (noise and cost per ray at this size).
  Case c{"gaussian", "shadowgraph", g.film(512, g.L), grid.spacing.x, {}, nullptr, 1.0};
  c.ref = g.shadowgraph(c.film);
  runBeams(h, c, "beam-box", cubic, cubicName, {beamAt(2, 0.5), beamAt(1, 2), beamAt(1, 4)},
           NoOptics{});
  TraceSettings ts;
  ts.stepSize = 0.5 * c.cell;
  h.run(c, "point-splat", "k1",
        "1 random ray per pixel; step 0.5 cell; RK4 unit-direction; histogram deposit; " +
            cubicName,
        [&] { return bench::splat(cubic, c.film, ts, kOneCore, 1.0, 512, nullptr); });
}

void selfocScene(Harness& h) {
  const bench::SelfocScene s;
  const RadialGrinMedium exact = s.exact();
  const UniformGrid grid = s.grid();
  const std::vector<double> n = s.samples();
  const SplineMedium<float> cubic(grid, n.data(), n.size(), s.n0);
  const bench::TrilinearMedium tri(grid, n.data(), s.n0);
  const bench::PlanarExitRefraction<RadialGrinMedium> exit{&exact, s.nOut, 2};
  Case c{"selfoc", "shadowgraph", s.film(128), grid.spacing.x, {}, nullptr, s.nOut};
  c.ref = s.shadowgraph(c.film);
  std::size_t kept = 0;
  for (unsigned char m : c.ref.mask)
    kept += m;
  h.notes << "- selfoc: n0 = " << s.n0 << ", a = " << s.a << " 1/m, thickness " << s.d
          << " m, in air, L = " << s.L << " m from the mid-plane (" << s.L - 0.5 * s.d
          << " m past the exit face); I(0) = " << s.irradiance(0) << "; "
          << num(100.0 * double(kept) / double(c.ref.mask.size())) << " % of the pixels are "
          << "fed from inside the launched rectangle and compared.\n";
  Menu menu;
  menu.steps = {4, 2, 1};
  runFamilies(h, c, exact, "exact analytic n", menu, exit);
  runBeams(h, c, "cubic-grid", cubic, "cubic B-spline (float) on " + gridName(grid),
           {BeamOptions{}}, exit);
  runBeams(h, c, "trilinear", tri, "trilinear on " + gridName(grid), {BeamOptions{}}, exit);
}

// The shared part of the shock and demo scenes: gridded media, references at
// the finest settings, all families in both modes.
void griddedScene(Harness& h, const std::string& name, const UniformGrid& grid,
                  const std::vector<double>& n, double ambient, const Film& shadowFilm,
                  const SchlierenSetup& setup, const Menu& menu) {
  const SplineMedium<float> cubic(grid, n.data(), n.size(), ambient);
  const bench::TrilinearMedium tri(grid, n.data(), ambient);
  const std::string cubicName = "cubic B-spline (float) on " + gridName(grid);
  const std::string triName = "trilinear (n, central-difference grad n) on the same grid";
  const BeamOptions finest = beamAt(8, 0.5); // the step matters far less than the beam size
  for (int mode = 0; mode < 2; ++mode) {
    Case c{name,       mode ? "schlieren" : "shadowgraph",
           shadowFilm, grid.spacing.x,
           {},         mode ? &setup : nullptr,
           ambient};
    if (mode) c.film.screenDistance = 0; // focused on the mid-plane
    c.ref = convergedReference(h, c, cubic, cubicName, finest);
    runFamilies(h, c, cubic, cubicName, menu, NoOptics{});
    runBeams(h, c, "trilinear", tri, triName, {BeamOptions{}}, NoOptics{});
  }
}

// The shock's grid, n on it, films and bench, shared by its two sets of families.
struct ShockBench {
  bench::ShockScene s;
  UniformGrid grid;
  std::vector<double> n;
  double K = 0, ambient = 0;
  Film film;
  SchlierenSetup setup;
};

ShockBench shockBench() {
  ShockBench b;
  b.grid = b.s.grid();
  const std::vector<double> rho = b.s.density();
  const GladstoneDaleMixture air({}, 532e-9);
  b.n.resize(rho.size());
  air.refractiveIndex(rho.data(), {}, rho.size(), b.n.data(), "rho");
  b.K = gladstoneDaleCoefficient("air", 532e-9);
  b.ambient = 1.0 + b.K * b.s.rhoAmbient;
  b.film.width = b.film.height = 64;
  b.film.window = {-8e-3, -8e-3, 8e-3, 8e-3};
  b.film.screenDistance = 0.1;
  b.setup.cutoff.blockedFraction = 0.5;
  b.setup.source.size = 3e-3;
  return b;
}

void shockScene(Harness& h) {
  const ShockBench b = shockBench();
  const bench::ShockScene& s = b.s;
  h.notes << "- shock: spherical front, radius " << s.radius << " m, rho " << s.rhoAmbient << " -> "
          << s.rhoShock << " kg/m^3 with tanh half-width " << s.halfWidth << " m (grid spacing "
          << b.grid.spacing.x << " m), decaying behind over " << s.decay << " m to " << s.rhoCore
          << " kg/m^3; K(air, 532 nm) = " << b.K
          << " m^3/kg; shadowgraph L = " << b.film.screenDistance
          << " m; schlieren f2 = 1 m, slit image 3 mm, half cut off.\n";
  Menu menu;
  menu.sampled = {4, 16};
  griddedScene(h, "shock", b.grid, b.n, b.ambient, b.film, b.setup, menu);
}

// ------------------------------------------------------ gradient methods

// The filter's reconstructions of grad n on uniform grids, each built as the
// filter builds it (float spline, upsampling first), timed on one core.
struct GradientVariant {
  const char* family;
  int upsample;
  GradientMethod method;
  const char* what;
};
const GradientVariant kGradientVariants[] = {
    {"gradient-spline", 1, GradientMethod::SplineDerivative, "spline derivative"},
    {"gradient-fd", 1, GradientMethod::GridGradient, "splined 4th-order central differences"},
    {"gradient-spectral", 1, GradientMethod::Spectral, "splined cosine-series derivatives"},
    {"upsample2-spline", 2, GradientMethod::SplineDerivative,
     "spectral upsampling by 2, then spline derivative"},
    {"upsample2-spectral", 2, GradientMethod::Spectral,
     "spectral upsampling by 2, then cosine-series derivatives"},
};

// Subdivision 2 is the default; 4 shows how much of the error is the beams'.
// Steps are in input cells, as in the filter, so upsampling changes only the field.
const BeamOptions kGradientBeams[] = {beamAt(2, 0.5), beamAt(4, 0.5)};

// Builds each variant's medium once and renders every case with it.
void gradientFamilies(Harness& h, const std::vector<const Case*>& cases, const UniformGrid& grid,
                      const std::vector<double>& n, double ambient) {
  for (const GradientVariant& v : kGradientVariants) {
    bench::Meter meter;
    UniformGrid fine = grid;
    std::vector<double> up;
    if (v.upsample > 1) up = spectralUpsample(grid, n, v.upsample, fine, kOneCore);
    const std::vector<double>& samples = v.upsample > 1 ? up : n;
    const SplineMedium<float> medium(fine, samples.data(), samples.size(), ambient, v.method,
                                     kOneCore);
    const double build = meter.stop().wall;
    const double bytes = double(medium.storageBytes()) / double(grid.sampleCount());
    const std::string name = std::string(v.what) + " (float) on " + gridName(fine) +
                             "; medium built in " + num(build) + " s on one core, " + num(bytes) +
                             " B per input point, " + num(100 * medium.quietFraction(), 2) +
                             " % of bricks quiet";
    for (const Case* c : cases)
      for (const BeamOptions& o : kGradientBeams) {
        h.run(*c, v.family, label(o), describe(o, *c, name),
              [&] { return beams(medium, *c, o, NoOptics{}); });
        h.rows.back().buildSeconds = build;
        h.rows.back().bytesPerPoint = bytes;
      }
  }
}

void gaussianGradients(Harness& h) {
  const bench::GaussianScene g;
  const UniformGrid grid = g.grid();
  const double f2 = 1.0, source = 4e-3;
  const SchlierenSetup setup = gaussianBench(f2, source);
  Case c{"gaussian", "shadowgraph", g.film(128, g.L), grid.spacing.x, {}, nullptr, 1.0};
  c.ref = g.shadowgraph(c.film);
  Case s{"gaussian", "schlieren", g.film(64, 0.0), grid.spacing.x, {}, &setup, 1.0};
  s.ref = g.schlieren(s.film, f2, source);
  h.notes << "- gradient families (gaussian, shock-exact): each medium is built once on one "
             "core and its build time (build_s, not in wall_s) and storage per input grid point "
             "(bytes_per_point, the coefficients with their padding and the quiet-brick map) "
             "fill the last two columns; steps are in input cells, as in the filter.\n";
  gradientFamilies(h, {&c, &s}, grid, g.samples(), 1.0);
}

// The shock against its exact medium (scene "shock-exact"): the "shock" scene's
// converged reference is the spline-derivative medium itself, which would
// favour that reconstruction. The front's half-width is 0.15 mm (0.47 cell);
// the reference steps at 0.04 mm, under a third of it.
void shockGradients(Harness& h) {
  const ShockBench b = shockBench();
  const bench::ShockMedium exact{b.s, b.K};
  const std::string exactName = "exact analytic n and grad n (no grid)";
  const double refStep = 0.04e-3 / b.grid.spacing.x; // in cells
  h.notes << "- shock-exact: the shock's field and films judged against its exact medium (n = 1 + "
             "K rho(r), grad n = K rho'(r) r/|r| from the formula the grid is sampled from); the "
             "gradient families run here. The shock scene keeps its converged spline reference: "
             "it isolates the imager's own error on the gridded field (beams, steps, "
             "integrators), which this reference would bury under the field's.\n";
  Case cases[2];
  for (int mode = 0; mode < 2; ++mode) {
    Case& c = cases[mode];
    c = Case{"shock-exact",
             mode ? "schlieren" : "shadowgraph",
             b.film,
             b.grid.spacing.x,
             {},
             mode ? &b.setup : nullptr,
             b.ambient};
    if (mode) c.film.screenDistance = 0;
    c.ref = convergedReference(h, c, exact, exactName, beamAt(8, refStep));
    // The exact field at coarser settings: the reference's own convergence
    // (half the beams; twice the step, cheaper than half and as telling at
    // RK4's fourth order) and the error of the beams alone at the defaults,
    // to hold against the grid reconstructions' total.
    runBeams(h, c, "exact-medium", exact, exactName,
             {beamAt(2, 0.5), beamAt(4, 0.5), beamAt(4, refStep), beamAt(8, 2 * refStep)},
             NoOptics{});
    const bench::Row &beams4 = h.rows.end()[-2], &step2 = h.rows.back();
    h.notes << "  - its own convergence: subdivision 4 at the same step differs by RMS "
            << num(beams4.err.rms, 2) << " (max " << num(beams4.err.max, 2)
            << "), so at second order in the beam size subdivision 8 is off by about a third "
               "of that; twice the step differs by RMS "
            << num(step2.err.rms, 2) << " (max " << num(step2.err.max, 2) << ").\n";
  }
  gradientFamilies(h, {&cases[0], &cases[1]}, b.grid, b.n, b.ambient);
}

void demoScene(Harness& h, const std::string& path) {
  bench::VtiVolume vol;
  try {
    vol = bench::readVti(path, "rho");
  } catch (const std::exception& e) {
    h.notes << "- demo: skipped (" << e.what() << ").\n";
    std::cerr << "demo scene skipped: " << e.what() << "\n";
    return;
  }
  const GladstoneDaleMixture air({}, 532e-9);
  std::vector<double> n(vol.values.size());
  air.refractiveIndex(vol.values.data(), {}, n.size(), n.data(), "rho");
  const double ambient = n[0]; // the faces are exactly ambient air
  Film f;
  f.axis = 1; // side view: the plume rises along image u = z
  f.width = f.height = 64;
  const Box b = vol.grid.bounds();
  f.window = {b.lo.z, b.lo.x, b.hi.z, b.hi.x};
  f.screenDistance = 0.3;
  SchlierenSetup setup;
  setup.cutoff.blockedFraction = 0.5;
  setup.source.size = 2e-3;
  h.notes << "- demo: " << path << ", " << vol.grid.dims[0] << "^3 points, spacing "
          << vol.grid.spacing.x
          << " m, viewed along +y (image u = z, v = x); shadowgraph L = " << f.screenDistance
          << " m; schlieren f2 = 1 m, slit image 2 mm, half cut off.\n";
  Menu menu;
  menu.impulse = {1, 2};
  menu.opticalVector = {0.5};
  menu.euler = {0.5};
  menu.sampled = {4, 16};
  griddedScene(h, "demo", vol.grid, n, ambient, f, setup, menu);
}

} // namespace

int main(int argc, char** argv) {
  std::string out = "Benchmarks/results", data = "Data/demo_volume.vti";
  std::set<std::string> scenes{"gaussian", "gaussian512",        "selfoc",         "shock",
                               "demo",     "gaussian-gradients", "shock-gradients"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--data" && i + 1 < argc) {
      data = argv[++i];
    } else if (a == "--scenes" && i + 1 < argc) {
      scenes.clear();
      std::stringstream list(argv[++i]);
      for (std::string s; std::getline(list, s, ',');)
        if (s == "gradients")
          scenes.insert({"gaussian-gradients", "shock-gradients"});
        else
          scenes.insert(s);
    } else {
      std::cerr << "usage: " << argv[0] << " [--out DIR] [--data FILE.vti] [--scenes a,b,...]\n";
      return 2;
    }
  }
  Harness h;
  try {
    if (scenes.count("gaussian")) gaussianScene(h, false);
    if (scenes.count("gaussian512")) gaussianScene(h, true);
    if (scenes.count("selfoc")) selfocScene(h);
    if (scenes.count("shock")) shockScene(h);
    if (scenes.count("demo")) demoScene(h, data);
    if (scenes.count("gaussian-gradients")) gaussianGradients(h);
    if (scenes.count("shock-gradients")) shockGradients(h);
    bench::writeCsv(out + "/speed_error.csv", h.rows);
    std::ofstream notes(out + "/notes.md");
    notes << h.notes.str();
  } catch (const std::exception& e) {
    std::cerr << "speed_error: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "wrote " << out << "/speed_error.csv (" << h.rows.size() << " runs) and notes.md\n";
  return 0;
}
