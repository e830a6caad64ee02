#include "schlieren/sensor/Rasterizer.h"

#include <algorithm>
#include <cmath>

namespace schlieren {

namespace {

// A convex polygon of at most 3 + 4 vertices (a triangle clipped by a box).
struct Poly {
  Point2 p[8];
  int n = 0;
};

// Keeps the part of `in` where coordinate `axis` (0 u, 1 v) is >= value (keepAbove)
// or <= value: one Sutherland-Hodgman pass.
void clip(const Poly& in, int axis, double value, bool keepAbove, Poly& out) {
  out.n = 0;
  if (in.n == 0) return;
  auto coord = [axis](const Point2& q) { return axis == 0 ? q.u : q.v; };
  auto inside = [&](const Point2& q) { return keepAbove ? coord(q) >= value : coord(q) <= value; };
  Point2 prev = in.p[in.n - 1];
  bool prevIn = inside(prev);
  for (int k = 0; k < in.n; ++k) {
    const Point2 cur = in.p[k];
    const bool curIn = inside(cur);
    if (curIn != prevIn) {
      const double t = (value - coord(prev)) / (coord(cur) - coord(prev));
      Point2 x{prev.u + t * (cur.u - prev.u), prev.v + t * (cur.v - prev.v)};
      if (axis == 0)
        x.u = value;
      else
        x.v = value; // exact on the clip line
      out.p[out.n++] = x;
    }
    if (curIn) out.p[out.n++] = cur;
    prev = cur;
    prevIn = curIn;
  }
}

// Fan from the first vertex: the products are of local differences, so a tiny
// polygon far from the origin keeps full relative precision.
double polyArea(const Poly& q) {
  double s = 0.0;
  for (int k = 1; k + 1 < q.n; ++k)
    s += (q.p[k].u - q.p[0].u) * (q.p[k + 1].v - q.p[0].v) -
         (q.p[k + 1].u - q.p[0].u) * (q.p[k].v - q.p[0].v);
  return 0.5 * std::fabs(s);
}

Poly triangle(const Point2& a, const Point2& b, const Point2& c) {
  Poly t;
  t.p[0] = a, t.p[1] = b, t.p[2] = c;
  t.n = 3;
  return t;
}

int clampIndex(double x, int n) {
  if (!(x > 0.0)) return 0;
  if (x >= double(n - 1)) return n - 1;
  return int(x);
}

// Triangle abc's bounding box in pixels from the grid's corner (pixel i
// spans [i, i + 1)).
struct PixelExtent {
  double fi0, fi1, fj0, fj1;
  bool offFilm(const PixelGrid& g) const {
    return fi1 < 0 || fj1 < 0 || fi0 >= g.width || fj0 >= g.height;
  }
};
PixelExtent pixelExtent(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c) {
  const double umin = std::min({a.u, b.u, c.u}), umax = std::max({a.u, b.u, c.u});
  const double vmin = std::min({a.v, b.v, c.v}), vmax = std::max({a.v, b.v, c.v});
  return {(umin - g.u0) / g.du, (umax - g.u0) / g.du, (vmin - g.v0) / g.dv, (vmax - g.v0) / g.dv};
}

// Where deposits go: plain doubles, or a fixed-point film.
struct DoubleSink {
  double* fb;
  void add(std::size_t k, double x) const { fb[k] += x; }
};
struct FixedSink {
  FixedFilm* fb;
  void add(std::size_t k, double x) const { fb->add(k, x); }
};

// Calls f(cell) for the part `cell` of triangle abc inside each pixel's
// sensitive square, pixel rows [rowBegin, rowEnd), and adds what it returns
// to the pixel.
template <class F, class Sink>
void forEachCell(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                 int rowBegin, int rowEnd, const F& f, const Sink& fb) {
  const PixelExtent e = pixelExtent(g, a, b, c);
  if (e.offFilm(g)) return;
  const double lo = 0.5 * (1.0 - std::sqrt(g.fillFactor)), hi = 1.0 - lo;
  const int i0 = clampIndex(e.fi0, g.width), i1 = clampIndex(e.fi1, g.width);
  const int j0 = std::max(clampIndex(e.fj0, g.height), rowBegin);
  const int j1 = std::min(clampIndex(e.fj1, g.height), rowEnd - 1);
  const Poly tri = triangle(a, b, c);
  for (int j = j0; j <= j1; ++j) {
    Poly t, row;
    clip(tri, 1, g.v0 + (j + lo) * g.dv, true, t);
    clip(t, 1, g.v0 + (j + hi) * g.dv, false, row);
    if (row.n == 0) continue;
    const std::size_t line = std::size_t(j) * std::size_t(g.width);
    for (int i = i0; i <= i1; ++i) {
      Poly x, cell;
      clip(row, 0, g.u0 + (i + lo) * g.du, true, x);
      clip(x, 0, g.u0 + (i + hi) * g.du, false, cell);
      if (cell.n) fb.add(line + std::size_t(i), f(cell));
    }
  }
}

// sin(x) / x.
double sinc(double x) {
  return std::fabs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x;
}

// The integral of cos(p0 + k . (x - a)) over the convex polygon q, exact: by
// the divergence theorem it is the sum over the edges of (k . nu) sinc(beta /
// 2) sin(phase at the edge's midpoint) / |k|^2, nu the edge's outward normal
// times its length and beta = k . edge. Where the phase varies by less than
// 1e-5 rad over the polygon (the sum would cancel), area x cos(phase at the
// centroid), whose error is below 1e-10 of the area.
double cosineIntegral(const Poly& q, const Point2& a, double p0, double ku, double kv) {
  double umin = q.p[0].u, umax = umin, vmin = q.p[0].v, vmax = vmin;
  for (int k = 1; k < q.n; ++k) {
    umin = std::min(umin, q.p[k].u), umax = std::max(umax, q.p[k].u);
    vmin = std::min(vmin, q.p[k].v), vmax = std::max(vmax, q.p[k].v);
  }
  const double k2 = ku * ku + kv * kv;
  if (std::sqrt(k2) * std::hypot(umax - umin, vmax - vmin) < 1e-5) {
    // Centroid of the fan's triangles, weighted by their areas.
    double cu = 0, cv = 0, w = 0;
    for (int k = 1; k + 1 < q.n; ++k) {
      const double t = std::fabs(signedArea(q.p[0], q.p[k], q.p[k + 1]));
      cu += t * (q.p[0].u + q.p[k].u + q.p[k + 1].u) / 3.0;
      cv += t * (q.p[0].v + q.p[k].v + q.p[k + 1].v) / 3.0;
      w += t;
    }
    if (!(w > 0)) return 0.0;
    return w * std::cos(p0 + ku * (cu / w - a.u) + kv * (cv / w - a.v));
  }
  // The clipped polygon keeps the triangle's orientation: make it counter-clockwise.
  double orient = 0;
  for (int k = 1; k + 1 < q.n; ++k)
    orient += signedArea(q.p[0], q.p[k], q.p[k + 1]);
  const double sign = orient >= 0 ? 1.0 : -1.0;
  double sum = 0;
  for (int k = 0; k < q.n; ++k) {
    const Point2& p = q.p[k];
    const Point2& r = q.p[(k + 1) % q.n];
    const double du = r.u - p.u, dv = r.v - p.v;
    const double knu = sign * (ku * dv - kv * du), beta = ku * du + kv * dv;
    const double mid = p0 + ku * (0.5 * (p.u + r.u) - a.u) + kv * (0.5 * (p.v + r.v) - a.v);
    sum += knu * sinc(0.5 * beta) * std::sin(mid);
  }
  return sum / k2;
}

} // namespace

double overlapArea(const Point2& a, const Point2& b, const Point2& c, double u0, double v0,
                   double u1, double v1) {
  Poly p = triangle(a, b, c), q;
  clip(p, 0, u0, true, q);
  clip(q, 0, u1, false, p);
  clip(p, 1, v0, true, q);
  clip(q, 1, v1, false, p);
  return polyArea(p);
}

namespace {

template <class Sink>
void boxInto(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c, double power,
             const Sink& fb, int rowBegin, int rowEnd, double degenerateArea) {
  const double area = std::fabs(signedArea(a, b, c));
  const PixelExtent e = pixelExtent(g, a, b, c);
  if (e.offFilm(g)) return;
  // The sensitive square of pixel i spans [i + lo, i + hi] pixels (0 and 1 at
  // a fill factor of 1, where the clip lines below are the pixel's edges).
  const double lo = 0.5 * (1.0 - std::sqrt(g.fillFactor)), hi = 1.0 - lo;
  if (!(area > degenerateArea)) { // a caustic point: all the power at the centroid
    const double cu = (a.u + b.u + c.u) / 3.0, cv = (a.v + b.v + c.v) / 3.0;
    const double xu = (cu - g.u0) / g.du, xv = (cv - g.v0) / g.dv;
    const double fi = std::floor(xu), fj = std::floor(xv);
    const bool sensed =
        g.fillFactor == 1.0 || (xu - fi >= lo && xu - fi <= hi && xv - fj >= lo && xv - fj <= hi);
    if (sensed && fi >= 0 && fj >= 0 && fi < g.width && fj < g.height && fj >= rowBegin &&
        fj < rowEnd)
      fb.add(std::size_t(fj) * std::size_t(g.width) + std::size_t(fi), power);
    return;
  }
  // Entirely inside one pixel (fully on the film) that senses all of it: no
  // clipping needed.
  if (g.fillFactor == 1.0 && e.fi0 >= 0 && e.fj0 >= 0 && e.fi1 < g.width && e.fj1 < g.height &&
      int(e.fi0) == int(e.fi1) && int(e.fj0) == int(e.fj1)) {
    if (int(e.fj0) >= rowBegin && int(e.fj0) < rowEnd)
      fb.add(std::size_t(e.fj0) * std::size_t(g.width) + std::size_t(e.fi0), power);
    return;
  }
  const double scale = power / area;
  forEachCell(
      g, a, b, c, rowBegin, rowEnd, [&](const Poly& cell) { return scale * polyArea(cell); }, fb);
}

template <class Sink>
void cosineInto(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                double amplitude, const std::array<double, 3>& phase, const Sink& fb, int rowBegin,
                int rowEnd, double degenerateArea) {
  const double twice = 2.0 * signedArea(a, b, c);
  if (!(std::fabs(twice) > 2.0 * degenerateArea)) return; // a point carries no area to integrate
  // The phase's gradient k from its vertex values: phase(x) = phase[0] + k . (x - a).
  const double eu = b.u - a.u, ev = b.v - a.v, fu = c.u - a.u, fv = c.v - a.v;
  const double db = phase[1] - phase[0], dc = phase[2] - phase[0];
  const double ku = (db * fv - dc * ev) / twice, kv = (dc * eu - db * fu) / twice;
  forEachCell(
      g, a, b, c, rowBegin, rowEnd,
      [&](const Poly& cell) { return amplitude * cosineIntegral(cell, a, phase[0], ku, kv); }, fb);
}

} // namespace

void depositBox(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c, double power,
                double* fb, int rowBegin, int rowEnd, double degenerateArea) {
  boxInto(g, a, b, c, power, DoubleSink{fb}, rowBegin, rowEnd, degenerateArea);
}
void depositBox(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c, double power,
                FixedFilm& fb, int rowBegin, int rowEnd, double degenerateArea) {
  boxInto(g, a, b, c, power, FixedSink{&fb}, rowBegin, rowEnd, degenerateArea);
}

void depositCosine(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                   double amplitude, const std::array<double, 3>& phase, double* fb, int rowBegin,
                   int rowEnd, double degenerateArea) {
  cosineInto(g, a, b, c, amplitude, phase, DoubleSink{fb}, rowBegin, rowEnd, degenerateArea);
}
void depositCosine(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                   double amplitude, const std::array<double, 3>& phase, FixedFilm& fb,
                   int rowBegin, int rowEnd, double degenerateArea) {
  cosineInto(g, a, b, c, amplitude, phase, FixedSink{&fb}, rowBegin, rowEnd, degenerateArea);
}

namespace {
// A cell index from a floored coordinate, held where a long holds it.
long cellIndex(double x) {
  return long(std::clamp(x, -1e15, 1e15));
}
} // namespace

double latticeMean(const Point2& a, const Point2& b, const Point2& c, const CellField& f) {
  const double area = std::fabs(signedArea(a, b, c));
  const double i0 = std::floor((std::min({a.u, b.u, c.u}) - f.u0) / f.du);
  const double i1 = std::floor((std::max({a.u, b.u, c.u}) - f.u0) / f.du);
  const double j0 = std::floor((std::min({a.v, b.v, c.v}) - f.v0) / f.dv);
  const double j1 = std::floor((std::max({a.v, b.v, c.v}) - f.v0) / f.dv);
  const double cells = (i1 - i0 + 1) * (j1 - j0 + 1);
  if (!(area > 0) || !(cells <= double(1 << 20)))
    return f.value(cellIndex(std::floor(((a.u + b.u + c.u) / 3.0 - f.u0) / f.du)),
                   cellIndex(std::floor(((a.v + b.v + c.v) / 3.0 - f.v0) / f.dv)));
  if (cells == 1) return f.value(long(i0), long(j0));
  const Poly tri = triangle(a, b, c);
  double sum = 0;
  for (long j = long(j0); j <= long(j1); ++j) {
    Poly t, row;
    clip(tri, 1, f.v0 + double(j) * f.dv, true, t);
    clip(t, 1, f.v0 + double(j + 1) * f.dv, false, row);
    if (row.n == 0) continue;
    for (long i = long(i0); i <= long(i1); ++i) {
      Poly x, cell;
      clip(row, 0, f.u0 + double(i) * f.du, true, x);
      clip(x, 0, f.u0 + double(i + 1) * f.du, false, cell);
      if (cell.n) sum += f.value(i, j) * polyArea(cell);
    }
  }
  return sum / area;
}

namespace {
template <class Sink>
void mappedInto(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                const Point2& A, const Point2& B, const Point2& C, const CellField& field,
                const Sink& fb, int rowBegin, int rowEnd) {
  const double twice = 2.0 * signedArea(a, b, c);
  if (twice == 0.0) return; // no area on the film
  // Barycentric weights of p in abc, then the same weights of A, B, C.
  auto map = [&](const Point2& p) {
    const double wb = ((p.u - a.u) * (c.v - a.v) - (c.u - a.u) * (p.v - a.v)) / twice;
    const double wc = ((b.u - a.u) * (p.v - a.v) - (p.u - a.u) * (b.v - a.v)) / twice;
    return Point2{A.u + wb * (B.u - A.u) + wc * (C.u - A.u),
                  A.v + wb * (B.v - A.v) + wc * (C.v - A.v)};
  };
  forEachCell(
      g, a, b, c, rowBegin, rowEnd,
      [&](const Poly& cell) {
        // The cell's image, fanned into triangles from its first vertex.
        const Point2 p0 = map(cell.p[0]);
        double sum = 0;
        Point2 prev = map(cell.p[1]);
        for (int k = 2; k < cell.n; ++k) {
          const Point2 next = map(cell.p[k]);
          const double w = std::fabs(signedArea(cell.p[0], cell.p[k - 1], cell.p[k]));
          sum += w * latticeMean(p0, prev, next, field);
          prev = next;
        }
        return sum;
      },
      fb);
}

template <class Sink>
void impulseInto(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                 double power, const Sink& fb, int rowBegin, int rowEnd) {
  const double s = signedArea(a, b, c);
  if (s == 0.0) return;
  const double value = power / std::fabs(s) * g.du * g.dv * g.fillFactor;
  const double umin = std::min({a.u, b.u, c.u}), umax = std::max({a.u, b.u, c.u});
  const double vmin = std::min({a.v, b.v, c.v}), vmax = std::max({a.v, b.v, c.v});
  const int i0 = std::max(0, int(std::ceil((umin - g.u0) / g.du - 0.5)));
  const int i1 = std::min(g.width - 1, int(std::floor((umax - g.u0) / g.du - 0.5)));
  const int j0 = std::max(rowBegin, int(std::ceil((vmin - g.v0) / g.dv - 0.5)));
  const int j1 = std::min(rowEnd - 1, int(std::floor((vmax - g.v0) / g.dv - 0.5)));
  const double sign = s > 0 ? 1.0 : -1.0;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const Point2 p{g.u0 + (i + 0.5) * g.du, g.v0 + (j + 0.5) * g.dv};
      // Half-open edge test so a centre on a shared edge counts once.
      const double w0 = sign * signedArea(b, c, p), w1 = sign * signedArea(c, a, p),
                   w2 = sign * signedArea(a, b, p);
      if (w0 >= 0 && w1 >= 0 && w2 >= 0 && (w0 > 0 || w1 > 0 || w2 > 0))
        fb.add(std::size_t(j) * std::size_t(g.width) + std::size_t(i), value);
    }
}
} // namespace

void depositMapped(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                   const Point2& A, const Point2& B, const Point2& C, const CellField& field,
                   double* fb, int rowBegin, int rowEnd) {
  mappedInto(g, a, b, c, A, B, C, field, DoubleSink{fb}, rowBegin, rowEnd);
}
void depositMapped(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                   const Point2& A, const Point2& B, const Point2& C, const CellField& field,
                   FixedFilm& fb, int rowBegin, int rowEnd) {
  mappedInto(g, a, b, c, A, B, C, field, FixedSink{&fb}, rowBegin, rowEnd);
}

void depositImpulse(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                    double power, double* fb, int rowBegin, int rowEnd) {
  impulseInto(g, a, b, c, power, DoubleSink{fb}, rowBegin, rowEnd);
}
void depositImpulse(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                    double power, FixedFilm& fb, int rowBegin, int rowEnd) {
  impulseInto(g, a, b, c, power, FixedSink{&fb}, rowBegin, rowEnd);
}

} // namespace schlieren
