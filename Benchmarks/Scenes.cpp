#include "Scenes.h"

#include "schlieren/rays/Trace.h"
#include "schlieren/support/Constants.h"

#include <algorithm>
#include <stdexcept>

namespace bench {

namespace {

using schlieren::kPi;

template <class F> Reference pixelReference(const Film& f, const F& value) {
  const schlieren::PixelGrid g = f.pixels();
  Reference ref;
  ref.value.resize(std::size_t(g.width) * std::size_t(g.height));
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i)
      ref.value[std::size_t(j) * std::size_t(g.width) + std::size_t(i)] =
          value(g.u0 + i * g.du, g.v0 + j * g.dv, g.u0 + (i + 1) * g.du, g.v0 + (j + 1) * g.dv);
  return ref;
}

} // namespace

// ---------------------------------------------------------------- Gaussian

GaussianBump GaussianScene::exact() const {
  GaussianBump m;
  m.s = sigma;
  m.A = Phi0 / (std::sqrt(2 * kPi) * sigma);
  m.box = {{-4 * sigma, -4 * sigma, -4 * sigma}, {4 * sigma, 4 * sigma, 4 * sigma}};
  return m;
}

schlieren::UniformGrid GaussianScene::grid() const {
  const GaussianBump m = exact();
  schlieren::UniformGrid g;
  const double h = sigma / cellsPerSigma;
  g.origin = m.box.lo;
  g.spacing = {h, h, h};
  for (int a = 0; a < 3; ++a)
    g.dims[std::size_t(a)] = int(std::lround((m.box.hi[a] - m.box.lo[a]) / h)) + 1;
  return g;
}

namespace {
// The analytic medium's n at every point of the grid, x fastest.
template <class M> std::vector<double> indexOnGrid(const M& m, const schlieren::UniformGrid& g) {
  std::vector<double> n(g.sampleCount());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i)
        n[g.linearIndex(i, j, k)] = m.sample(g.worldFromIndex({double(i), double(j), double(k)})).n;
  return n;
}
} // namespace

std::vector<double> GaussianScene::samples() const {
  return indexOnGrid(exact(), grid());
}

Film GaussianScene::film(int pixels, double screenDistance) const {
  return squareFilm(pixels, halfWindow, screenDistance);
}

double GaussianScene::deflection(double r) const {
  return -r / (sigma * sigma) * Phi0 * std::exp(-r * r / (2 * sigma * sigma));
}

double GaussianScene::irradiance(double R) const {
  const double s2 = sigma * sigma;
  auto d2 = [&](double r) { return (r * r / s2 - 1.0) / s2 * Phi0 * std::exp(-r * r / (2 * s2)); };
  // Pre-image r of R = r + L Phi'(r) by Newton from the paraxial guess.
  double r = R / (1.0 - L * Phi0 / s2);
  for (int it = 0; it < 60; ++it) {
    const double dr = (r + L * deflection(r) - R) / (1.0 + L * d2(r));
    r -= dr;
    if (std::fabs(dr) < 1e-15 * sigma) break;
  }
  const double tangential = r > 1e-9 * sigma ? 1.0 + L * deflection(r) / r : 1.0 - L * Phi0 / s2;
  return 1.0 / ((1.0 + L * d2(r)) * tangential);
}

Reference GaussianScene::shadowgraph(const Film& f) const {
  GaussianScene s = *this;
  s.L = f.screenDistance;
  return pixelReference(f, [&](double u0, double v0, double u1, double v1) {
    return cellAverage([&](double u, double v) { return s.irradiance(std::hypot(u, v)); }, u0, v0,
                       u1, v1, 6);
  });
}

Reference GaussianScene::schlieren(const Film& f, double f2, double sourceSize) const {
  // Camera focused on the mid-plane: the film shows the object undistorted, and
  // a slit image of height h behind a knife edge blocking half of it passes
  // 1/2 + f2 eps_v / h (docs/numerics.md 2.3). The pixel mean of eps_v = d Phi / dv is
  // exact by the divergence theorem: a difference of Phi along v, integrated
  // along u with erf.
  if (f.screenDistance != 0) throw std::invalid_argument("schlieren reference needs L = 0");
  const double c = std::sqrt(2.0) * sigma;
  auto g = [&](double v) { return std::exp(-v * v / (2 * sigma * sigma)); };
  Reference ref = pixelReference(f, [&](double u0, double v0, double u1, double v1) {
    const double alongU = sigma * std::sqrt(kPi / 2) * (std::erf(u1 / c) - std::erf(u0 / c));
    const double meanEps = Phi0 * alongU * (g(v1) - g(v0)) / ((u1 - u0) * (v1 - v0));
    return 0.5 + f2 * meanEps / sourceSize;
  });
  const double worst = f2 * Phi0 / sigma * std::exp(-0.5);
  if (worst > 0.5 * sourceSize) throw std::invalid_argument("schlieren reference saturates");
  ref.background = 0.5;
  return ref;
}

namespace {

// A ray launched parallel to z at radius r0 through the exact medium with
// steps of sigma / 200: film radius on the plane z = L and the exit slope.
// It runs along the box's diagonal, where the window's corners lie.
double thickFilm(const GaussianBump& m, double r0, double L, double* slope = nullptr) {
  schlieren::TraceSettings ts;
  ts.stepSize = m.s / 200;
  const double c = r0 / std::sqrt(2.0);
  const schlieren::TraceResult t =
      schlieren::traceRay(m, ts, schlieren::Ray{{c, c, m.box.lo.z}, {0, 0, 1}, 0});
  const double k = (t.ray.w.x + t.ray.w.y) / std::sqrt(2.0) / t.ray.w.z;
  if (slope) *slope = k;
  return (t.ray.r.x + t.ray.r.y) / std::sqrt(2.0) + (L - t.ray.r.z) * k;
}

} // namespace

double GaussianScene::thickResidualShadowgraph() const {
  const GaussianBump m = exact();
  const double rMax = std::sqrt(2.0) * halfWindow, dr = 1e-4 * sigma;
  double worst = 0;
  for (double r0 = 0.02 * sigma; r0 < rMax + 0.2 * sigma; r0 += 0.02 * sigma) {
    const double R = thickFilm(m, r0, L);
    const double dR = (thickFilm(m, r0 + dr, L) - thickFilm(m, r0 - dr, L)) / (2 * dr);
    worst = std::max(worst, std::fabs(r0 / (R * dR) - irradiance(R)));
  }
  return worst;
}

double GaussianScene::thickResidualSchlieren(double f2, double sourceSize) const {
  // At L = 0 the film shows the mid-plane; the thick object moves the image
  // slightly (I_map) and bends the exit slope away from eps(R). Bounded over
  // all azimuths by |I_map - 1| / 2 + f2 |I_map k - eps(R)| / h, in units of
  // the background 1/2.
  const GaussianBump m = exact();
  const double rMax = std::sqrt(2.0) * halfWindow, dr = 1e-4 * sigma;
  double worst = 0;
  for (double r0 = 0.02 * sigma; r0 < rMax + 0.2 * sigma; r0 += 0.02 * sigma) {
    double k;
    const double R = thickFilm(m, r0, 0.0, &k);
    const double dR = (thickFilm(m, r0 + dr, 0.0) - thickFilm(m, r0 - dr, 0.0)) / (2 * dr);
    const double map = r0 / (R * dR);
    const double diff =
        0.5 * std::fabs(map - 1.0) + f2 * std::fabs(map * k - deflection(R)) / sourceSize;
    worst = std::max(worst, diff / 0.5);
  }
  return worst;
}

// ------------------------------------------------------------------ Selfoc

schlieren::RadialGrinMedium SelfocScene::exact() const {
  schlieren::RadialGrinMedium m;
  m.n0 = n0;
  m.a = a;
  m.box = {{-halfBox, -halfBox, 0}, {halfBox, halfBox, d}};
  return m;
}

schlieren::UniformGrid SelfocScene::grid() const {
  // Five cells wider than the slab's box on each side, ten beyond the launched
  // light: the spline's mirror boundary flattens grad n within a few cells of
  // a face where n has a slope.
  schlieren::UniformGrid g;
  const double h = 2 * halfBox / 64, half = halfBox + 5 * h;
  g.dims = {75, 75, 17};
  g.origin = {-half, -half, 0};
  g.spacing = {h, h, d / 16};
  return g;
}

std::vector<double> SelfocScene::samples() const {
  return indexOnGrid(exact(), grid());
}

Film SelfocScene::film(int pixels) const {
  return squareFilm(pixels, halfWindow, L);
}

double SelfocScene::filmRadius(double r0) const {
  // docs/numerics.md 2.2: T_z = n(r0), Omega = n0 a / T_z; at the exit face
  // x = r0 cos(Omega d), T_r = -r0 n0 a sin(Omega d), kept across the face.
  const double Tz = n0 * std::sqrt(1.0 - a * a * r0 * r0), Om = n0 * a / Tz;
  const double x = r0 * std::cos(Om * d), Tr = -r0 * n0 * a * std::sin(Om * d);
  const double gap = L - 0.5 * d;
  return x + gap * Tr / std::sqrt(nOut * nOut - Tr * Tr);
}

double SelfocScene::preimage(double R) const {
  const double h = 1e-6;
  const double slope0 = (filmRadius(h) - filmRadius(-h)) / (2 * h);
  double r = R / slope0;
  for (int it = 0; it < 60; ++it) {
    const double dR = (filmRadius(r + h) - filmRadius(r - h)) / (2 * h);
    const double step = (filmRadius(r) - R) / dR;
    r -= step;
    if (std::fabs(step) < 1e-15) break;
  }
  return r;
}

double SelfocScene::irradiance(double R) const {
  const double h = 1e-6;
  if (R < 1e-9) {
    const double s = (filmRadius(h) - filmRadius(-h)) / (2 * h);
    return 1.0 / (s * s);
  }
  const double r0 = preimage(R);
  const double dR = (filmRadius(r0 + h) - filmRadius(r0 - h)) / (2 * h);
  return r0 / (R * dR);
}

Reference SelfocScene::shadowgraph(const Film& f) const {
  Reference ref = pixelReference(f, [&](double u0, double v0, double u1, double v1) {
    return cellAverage([&](double u, double v) { return irradiance(std::hypot(u, v)); }, u0, v0, u1,
                       v1, 6);
  });
  // Keep a pixel if the pre-images of its corners lie a pixel inside the
  // launched rectangle (the map is radial and monotone).
  const schlieren::PixelGrid g = f.pixels();
  const auto launch = f.launch();
  auto inside = [&](double u, double v) {
    const double R = std::hypot(u, v), s = R > 0 ? preimage(R) / R : 1.0;
    return std::fabs(u * s) <= launch[2] - g.du && std::fabs(v * s) <= launch[3] - g.dv;
  };
  ref.mask.assign(ref.value.size(), 0);
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const double u0 = g.u0 + i * g.du, v0 = g.v0 + j * g.dv;
      ref.mask[std::size_t(j) * std::size_t(g.width) + std::size_t(i)] =
          inside(u0, v0) && inside(u0 + g.du, v0) && inside(u0, v0 + g.dv) &&
          inside(u0 + g.du, v0 + g.dv);
    }
  return ref;
}

// ------------------------------------------------------------------- Shock

schlieren::UniformGrid ShockScene::grid() const {
  schlieren::UniformGrid g;
  const double h = 2 * half / (points - 1);
  g.dims = {points, points, points};
  g.origin = {-half, -half, -half};
  g.spacing = {h, h, h};
  return g;
}

double ShockScene::densityAt(double r) const {
  const double behind = std::max(radius - r, 0.0);
  const double inner = rhoCore + (rhoShock - rhoCore) * std::exp(-behind / decay);
  const double front = 0.5 * (1.0 - std::tanh((r - radius) / halfWidth));
  return rhoAmbient + (inner - rhoAmbient) * front;
}

double ShockScene::densitySlope(double r) const {
  const double e = std::exp(-std::max(radius - r, 0.0) / decay);
  const double inner = rhoCore + (rhoShock - rhoCore) * e;
  const double dInner = r < radius ? (rhoShock - rhoCore) * e / decay : 0.0;
  const double th = std::tanh((r - radius) / halfWidth);
  return dInner * 0.5 * (1.0 - th) - (inner - rhoAmbient) * 0.5 * (1.0 - th * th) / halfWidth;
}

std::vector<double> ShockScene::density() const {
  const schlieren::UniformGrid g = grid();
  std::vector<double> rho(g.sampleCount());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i)
        rho[g.linearIndex(i, j, k)] =
            densityAt(length(g.worldFromIndex({double(i), double(j), double(k)})));
  return rho;
}

} // namespace bench
