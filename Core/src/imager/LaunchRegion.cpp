// Where light must be launched for a film: per-column displacement bounds.
//
// Why the bound holds. Along the view axis z a ray's direction w turns at
// |dw/ds| = |grad n across w| / n <= (|grad n across z| + sin(theta) |dn/dz|) / n =: g,
// theta its angle to the axis, and its slope p = w_perp / w_z (0 at launch)
// changes at |dp/dz| <= g / cos^3(theta). Carried straight from the exit to
// the focus plane z_f (forwards or back), it lands displaced by
//   D = int p'(z) (z_f - z) dz,   so   |D| <= sec^3(theta_max) int g |z_f - z| dz,
// with each layer's and tile's gradient bounds over n's lower bound in g.
// theta_max <= 1.1 sigma for sigma = int g dz < 0.25 (theta <= sigma /
// cos(theta_max)): as displacementBound. The whole volume's sigma (from the
// whole gradient) bounds every ray's theta, and its drift inside the volume
// to R = tan(1.1 sigma) depth: the tiles within R of its own tile are the only
// ones whose gradients it can meet. Quiet columns then reach nowhere, and
// light is launched only where it can reach the window.
//
// Signed. Exactly, p_u' = (dn/du - p_u dn/dz) sec^2(theta) / n, so with
// dn/du within [-fall, rise] and |p_u| <= tan(theta_max), p_u' lies within
// [-F, R] for R = (rise + tan(theta_max) |dn/dz|) sec^2(theta_max) / n_min
// (F likewise). A layer whose lever z_f - z (signed along the light) lies in
// [a, b] moves the landing by at most h max(R b+, F a-) towards +u and
// h max(F b+, R a-) towards -u: light reaches a window's low edge only from
// columns whose n can rise towards it (ahead of the focus plane).
#include "schlieren/imager/Imager.h"

#include <algorithm>
#include <cmath>

namespace schlieren {

namespace {

// The float arithmetic of a lookup may exceed the exact bound a little (as
// in deflectionBound).
constexpr double kSlack = 1.0 + 1e-5;

// out[i] = the largest of in[i - r .. i + r] along rows (u) or columns (v).
void maxFilter(const std::vector<double>& in, std::vector<double>& out, int nu, int nv, int r,
               bool alongU) {
  out.assign(in.size(), 0.0);
  for (int v = 0; v < nv; ++v)
    for (int u = 0; u < nu; ++u) {
      double m = 0.0;
      const int c = alongU ? u : v, n = alongU ? nu : nv;
      for (int o = std::max(0, c - r); o <= std::min(n - 1, c + r); ++o)
        m = std::max(m, in[std::size_t(alongU ? v * nu + o : o * nu + u)]);
      out[std::size_t(v * nu + u)] = m;
    }
}

} // namespace

namespace {

// Per tile the unsigned reach and, where the columns have signed bounds, the
// reach towards -u, -v, +u, +v (else the unsigned reach on each side).
struct Reaches {
  std::vector<double> any;
  std::vector<std::array<double, 4>> side;
};

Reaches reaches(const DeflectionColumns& c, double focusPlane, double sign) {
  const int nu = c.tiles[0], nv = c.tiles[1];
  const std::size_t tiles = std::size_t(nu) * std::size_t(nv),
                    cells = tiles * std::size_t(std::max(0, c.layers));
  Reaches out;
  out.any.assign(tiles, INFINITY);
  out.side.assign(tiles, {INFINITY, INFINITY, INFINITY, INFINITY});
  const double nMin = c.lowestIndex, h = c.layerSize, depth = h * c.layers;
  if (!(nMin > 0) || !(h > 0) || tiles == 0 || c.across.size() != cells || c.along.size() != cells)
    return out;
  bool signs = true;
  for (int s = 0; s < 2; ++s)
    signs = signs && c.rise(s).size() == cells && c.fall(s).size() == cells;
  // The whole volume's deflection, from the whole gradient, bounds every
  // ray's tilt and how far it drifts inside the volume.
  double sigma = 0.0;
  for (int l = 0; l < c.layers; ++l) {
    double most = 0.0;
    for (std::size_t t = std::size_t(l) * tiles; t < std::size_t(l + 1) * tiles; ++t)
      most = std::max(most, std::hypot(double(c.across[t]), double(c.along[t])));
    sigma += most * h;
  }
  sigma *= kSlack / nMin;
  const double drift = displacementBound(sigma, depth, 0.5 * depth);
  if (!std::isfinite(drift)) return out;
  const double tilt = std::sin(1.1 * sigma), slope = std::tan(1.1 * sigma);
  const int ru = drift > 0 ? int(std::min(double(nu), std::ceil(drift / c.tileSize[0]))) : 0;
  const int rv = drift > 0 ? int(std::min(double(nv), std::ceil(drift / c.tileSize[1]))) : 0;
  std::vector<double> deflection(tiles, 0.0), weighted(tiles, 0.0), layer(tiles), rows, tube;
  // Signed: per tile the lever-weighted rise and fall towards each side
  // ({-u, -v, +u, +v}), and per layer the tube's rise and fall (u, v).
  std::vector<std::array<double, 4>> toward(signs ? tiles : 0, {0, 0, 0, 0});
  std::vector<double> slopes[4];
  for (int l = 0; l < c.layers; ++l) {
    const std::size_t at = std::size_t(l) * tiles;
    for (std::size_t t = 0; t < tiles; ++t)
      layer[t] = double(c.across[at + t]) + tilt * double(c.along[at + t]);
    maxFilter(layer, rows, nu, nv, ru, true);
    maxFilter(rows, tube, nu, nv, rv, false);
    const double z0 = c.layerOrigin + l * h, z1 = z0 + h;
    const double lever = std::max(std::fabs(focusPlane - z0), std::fabs(focusPlane - z1));
    for (std::size_t t = 0; t < tiles; ++t) {
      deflection[t] += tube[t] * h;
      weighted[t] += tube[t] * h * lever;
    }
    if (!signs) continue;
    // The slope's rate dp_u/dz = (dn/du - p_u dn/dz) sec^2(theta) / n rises
    // at most by (rise_u + tan(theta) |dn/dz|) sec^2 / n (fall likewise), and
    // carries to the focus plane by its lever, ahead of the layer (towards
    // the light) or behind it.
    for (int e = 0; e < 4; ++e) {
      const std::vector<float>& g = e % 2 == 0 ? c.rise(e / 2) : c.fall(e / 2);
      for (std::size_t t = 0; t < tiles; ++t)
        layer[t] = double(g[at + t]) + slope * double(c.along[at + t]);
      maxFilter(layer, rows, nu, nv, ru, true);
      maxFilter(rows, slopes[e], nu, nv, rv, false);
    }
    const double l0 = sign * (focusPlane - z0), l1 = sign * (focusPlane - z1);
    const double ahead = std::max({l0, l1, 0.0}), behind = std::max({-l0, -l1, 0.0});
    for (std::size_t t = 0; t < tiles; ++t)
      for (int s = 0; s < 2; ++s) {
        const double up = slopes[2 * s][t], down = slopes[2 * s + 1][t];
        toward[t][std::size_t(2 + s)] += h * std::max(up * ahead, down * behind);
        toward[t][std::size_t(s)] += h * std::max(down * ahead, up * behind);
      }
  }
  for (std::size_t t = 0; t < tiles; ++t) {
    const double s = deflection[t] * kSlack / nMin;
    if (!(s < 0.25)) continue;
    const double cosine = std::cos(1.1 * s);
    out.any[t] = weighted[t] * kSlack / nMin / (cosine * cosine * cosine);
    for (std::size_t e = 0; e < 4; ++e)
      out.side[t][e] = signs
                           ? std::min(out.any[t], toward[t][e] * kSlack / nMin / (cosine * cosine))
                           : out.any[t];
  }
  return out;
}

} // namespace

std::vector<double> columnDisplacements(const DeflectionColumns& c, double focusPlane) {
  return reaches(c, focusPlane, 1.0).any;
}

std::vector<std::array<double, 4>>
columnSideDisplacements(const DeflectionColumns& c, double focusPlane, bool negativeDirection) {
  return reaches(c, focusPlane, negativeDirection ? -1.0 : 1.0).side;
}

std::array<double, 4> columnLaunchWindow(const DeflectionColumns& c, const Box& box,
                                         const ImageLayout& l, double marginPixels,
                                         bool negativeDirection) {
  const std::vector<std::array<double, 4>> reach =
      columnSideDisplacements(c, l.focusPlane, negativeDirection);
  const int u = l.axes[0], v = l.axes[1];
  const std::array<double, 4>& w = l.window;
  std::array<double, 4> r = w;
  for (int tv = 0; tv < c.tiles[1]; ++tv)
    for (int tu = 0; tu < c.tiles[0]; ++tu) {
      const std::array<double, 4>& d =
          reach[std::size_t(tv) * std::size_t(c.tiles[0]) + std::size_t(tu)];
      // The tile's points whose light can land in the window (below its low
      // edge only light that moves up reaches it) and within the medium's
      // projection (light launched beside it travels straight).
      const double lo[2] = {std::max({box.lo[u], c.origin[0] + tu * c.tileSize[0], w[0] - d[2]}),
                            std::max({box.lo[v], c.origin[1] + tv * c.tileSize[1], w[1] - d[3]})};
      const double hi[2] = {
          std::min({box.hi[u], c.origin[0] + (tu + 1) * c.tileSize[0], w[2] + d[0]}),
          std::min({box.hi[v], c.origin[1] + (tv + 1) * c.tileSize[1], w[3] + d[1]})};
      if (!(lo[0] <= hi[0] && lo[1] <= hi[1])) continue;
      r = {std::min(r[0], lo[0]), std::min(r[1], lo[1]), std::max(r[2], hi[0]),
           std::max(r[3], hi[1])};
    }
  const double m = marginPixels * std::min(l.spacing[0], l.spacing[1]); // as launchWindow
  return {r[0] - m, r[1] - m, r[2] + m, r[3] + m};
}

} // namespace schlieren
