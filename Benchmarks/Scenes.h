#pragma once
// The scenes of the speed-against-error harness and their reference images.
#include "Harness.h"

#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/medium/Grid.h"
#include "schlieren/medium/Medium.h"

#include <cmath>
#include <vector>

namespace bench {

// Gaussian phase object n = 1 + A exp(-|r|^2 / (2 s^2)), Phi0 = A sqrt(2 pi) s.
using GaussianBump = schlieren::GaussianBumpMedium;

struct GaussianScene {
  double sigma = 1e-3, Phi0 = 2e-6; // 1/f = Phi0 / sigma^2 = 2 m^-1
  double L = 0.1;                   // screen distance, m
  double halfWindow = 3e-3;         // film window +-, m
  double cellsPerSigma = 6;         // grid spacing sigma / 6
  GaussianBump exact() const;       // box +-4 sigma
  schlieren::UniformGrid grid() const;
  std::vector<double> samples() const; // n at the grid points
  Film film(int pixels, double screenDistance) const;
  // Thin-object law at film radius R (exact for a thin object).
  double irradiance(double R) const;
  double deflection(double r) const; // d Phi / dr
  // Pixel-averaged references: shadowgraph; knife-edge schlieren with the
  // camera focused on the mid-plane (contrast = f2 eps_v / h, linear range).
  Reference shadowgraph(const Film& f) const;
  Reference schlieren(const Film& f, double f2, double sourceSize) const;
  // How far the thick 3D object departs from the thin law over the window
  // (max irradiance difference in units of the background, from rays traced
  // through the exact medium with tiny steps), for both references.
  double thickResidualShadowgraph() const;
  double thickResidualSchlieren(double f2, double sourceSize) const;
};

// Selfoc slab n^2 = n0^2 (1 - a^2 r^2), thickness d along z from z = 0, in air:
// exact thick-object shadowgraph (docs/numerics.md 2.2, axisymmetric).
struct SelfocScene {
  double n0 = 1.5, a = 1.5, d = 0.3, nOut = 1.0;
  double halfBox = 0.3, halfWindow = 0.25;
  double L = 0.2; // from the mid-plane: 0.05 m past the exit face
  schlieren::RadialGrinMedium exact() const;
  schlieren::UniformGrid grid() const; // 75 x 75 x 17 points, the box plus 5 cells a side
  std::vector<double> samples() const;
  Film film(int pixels) const;
  double filmRadius(double r0) const; // R(r0)
  double preimage(double R) const;    // r0(R)
  double irradiance(double R) const;  // r0 / (R dR/dr0)
  // Pixels whose light comes from outside the launched rectangle are masked.
  Reference shadowgraph(const Film& f) const;
};

// A spherical blast front in air sharper than the grid (10-90 % rise about
// 1 cell), on a 64^3 point grid over a 20 mm cube.
struct ShockScene {
  double rhoAmbient = 1.2, rhoShock = 3.2, rhoCore = 0.6;    // kg/m^3
  double radius = 6e-3, halfWidth = 0.15e-3, decay = 1.5e-3; // m
  int points = 64;
  double half = 10e-3;
  schlieren::UniformGrid grid() const;
  std::vector<double> density() const; // densityAt on the grid
  double densityAt(double r) const;    // rho at radius r
  double densitySlope(double r) const; // d rho / dr, the same formula differentiated
};

// The shock's exact medium, n = 1 + K rho(r), grad n = K rho'(r) r/|r|: the
// reference that judges how well a grid reconstruction renders the front.
struct ShockMedium {
  ShockScene s;
  double K = 0; // Gladstone-Dale coefficient, m^3/kg
  schlieren::MediumSample sample(const schlieren::Vec3& p) const {
    const double r = length(p);
    const double g = r > 0 ? K * s.densitySlope(r) / r : 0.0;
    return {1.0 + K * s.densityAt(r), p * g};
  }
  schlieren::Box bounds() const { return s.grid().bounds(); }
  double ambientIndex() const { return 1.0 + K * s.rhoAmbient; }
  // The decay behind the front starts at r = radius, where grad n has a kink:
  // steps land on it so that RK4 keeps its order.
  double distanceToInterface(const schlieren::Vec3& r, const schlieren::Vec3& dir) const {
    return schlieren::distanceToSphere(s.radius, r, dir);
  }
  // 20 half-widths past the front the tanh tail is below 1e-17: rays cross
  // the ambient shell straight, which halves the reference's cost.
  double quietDistance(const schlieren::Vec3& p, const schlieren::Vec3& dir) const {
    const double rq = s.radius + 20 * s.halfWidth;
    const double b = dot(p, dir), c = dot(p, p) - rq * rq;
    if (c <= 0) return 0.0;
    const double disc = b * b - c;
    return b >= 0 || disc < 0 ? INFINITY : -b - std::sqrt(disc);
  }
};

} // namespace bench
