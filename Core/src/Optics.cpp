#include "schlieren/Optics.h"

#include "schlieren/Error.h"
#include "schlieren/Snell.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace schlieren {

namespace {

const double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidInput(what);
}

// Fraction of a unit disc beyond the chord at signed distance t (t in radii).
double segmentFraction(double t) {
  if (t <= -1.0) return 1.0;
  if (t >= 1.0) return 0.0;
  return (std::acos(t) - t * std::sqrt(1.0 - t * t)) / kPi;
}

// Edge normal: the side it points to is open.
Point2 edgeNormal(double angle) {
  return {-std::sin(angle), std::cos(angle)};
}
Point2 edgeDirection(double angle) {
  return {std::cos(angle), std::sin(angle)};
}

// Where the knife edge sits along its normal so that blockedFraction of the
// undisturbed source image is covered.
double knifeOffset(const SchlierenSetup& s) {
  const double c = s.cutoff.blockedFraction, h = s.source.size;
  if (s.source.shape == SourceShape::Slit) return -0.5 * h + c * h;
  // Circle: solve segmentFraction(t) = 1 - c by bisection (monotone decreasing).
  double lo = -1.0, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (segmentFraction(mid) > 1.0 - c ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * 0.5 * h;
}

// Intersection of a ray with the sphere of signed radius R whose vertex is at
// z = vertexZ on the axis: the root nearest the vertex.
bool hitSurface(double vertexZ, double R, const Vec3& p, const Vec3& d, Vec3& hit, Vec3& normal) {
  const Vec3 c{0, 0, vertexZ + R};
  const Vec3 oc = p - c;
  const double b = dot(oc, d), q = dot(oc, oc) - R * R, disc = b * b - q;
  if (disc < 0) return false;
  const double sq = std::sqrt(disc);
  const double t1 = -b - sq, t2 = -b + sq;
  const Vec3 h1 = p + t1 * d, h2 = p + t2 * d;
  hit = std::fabs(h1.z - vertexZ) <= std::fabs(h2.z - vertexZ) ? h1 : h2;
  normal = (hit - c) * (1.0 / std::fabs(R));
  return true;
}

} // namespace

double SchlierenLens::frontRadius() const {
  return radius1 != 0 ? radius1 : 2.0 * (glassIndex - 1.0) * focalLength;
}
double SchlierenLens::backRadius() const {
  return radius2 != 0 ? radius2 : -2.0 * (glassIndex - 1.0) * focalLength;
}

double SchlierenLens::effectiveFocalLength() const {
  if (model == LensModel::Ideal) return focalLength;
  const double n = glassIndex, R1 = frontRadius(), R2 = backRadius(), t = thickness;
  return 1.0 / ((n - 1.0) * (1.0 / R1 - 1.0 / R2 + (n - 1.0) * t / (n * R1 * R2)));
}

double SchlierenLens::cutoffDistance() const {
  if (model == LensModel::Ideal) return focalLength;
  const double f = effectiveFocalLength(), n = glassIndex;
  return thickness + f * (1.0 - (n - 1.0) * thickness / (n * frontRadius()));
}

void SchlierenLens::validate() const {
  require(std::isfinite(focalLength) && focalLength > 0,
          "schlieren focal length must be finite and positive");
  require(std::isfinite(distance) && distance > 0, "schlieren lens distance must be positive");
  require(std::isfinite(aperture) && aperture >= 0, "lens aperture must be finite and >= 0");
  if (model == LensModel::Thick) {
    require(std::isfinite(glassIndex) && glassIndex > 1.0, "lens glass index must exceed 1");
    require(std::isfinite(thickness) && thickness > 0, "lens thickness must be positive");
    require(std::isfinite(radius1) && std::isfinite(radius2), "lens radii must be finite");
    const double f = effectiveFocalLength();
    std::ostringstream s;
    s << "thick lens (R1 = " << frontRadius() << ", R2 = " << backRadius() << ", t = " << thickness
      << ") does not converge light (focal length " << f << ")";
    require(std::isfinite(f) && f > 0, s.str());
  }
}

bool toCutoffPlane(const SchlierenLens& lens, const Vec3& p, const Vec3& d, Point2& out) {
  if (!(d.z > 1e-12)) return false;
  const double zL = lens.distance, rAp = 0.5 * lens.aperture;
  auto outside = [&](const Vec3& q) { return rAp > 0 && q.x * q.x + q.y * q.y > rAp * rAp; };
  if (lens.model == LensModel::Ideal) {
    const double t = (zL - p.z) / d.z;
    if (outside(p + t * d)) return false;
    const double f = lens.focalLength;
    out = {f * d.x / d.z, f * d.y / d.z};
    return std::isfinite(out.u) && std::isfinite(out.v);
  }
  const double n = lens.glassIndex;
  Vec3 h1, n1, w1, h2, n2, w2;
  if (!hitSurface(zL, lens.frontRadius(), p, d, h1, n1) || outside(h1)) return false;
  if (!refract(d, n1, 1.0, n, w1)) return false;
  if (!hitSurface(zL + lens.thickness, lens.backRadius(), h1, w1, h2, n2) || outside(h2))
    return false;
  if (!(h2.z > h1.z - 1e-12)) return false; // the surfaces cross outside the glass
  if (!refract(w1, n2, n, 1.0, w2) || !(w2.z > 1e-12)) return false; // TIR
  const double zc = zL + lens.cutoffDistance(), t = (zc - h2.z) / w2.z;
  out = {h2.x + t * w2.x, h2.y + t * w2.y};
  return std::isfinite(out.u) && std::isfinite(out.v);
}

void Cutoff::validate() const {
  require(std::isfinite(angle), "knife-edge angle must be finite");
  if (shape == CutoffShape::KnifeEdge) {
    std::ostringstream s;
    s << "knife-edge cutoff must be a fraction in [0, 1], got " << blockedFraction;
    require(blockedFraction >= 0 && blockedFraction <= 1, s.str());
  }
  if (shape == CutoffShape::CircularStop)
    require(std::isfinite(outerDiameter) && outerDiameter > 0,
            "circular stop needs a positive diameter");
  if (shape == CutoffShape::AnnularStop)
    require(std::isfinite(outerDiameter) && std::isfinite(innerDiameter) && innerDiameter >= 0 &&
                outerDiameter > innerDiameter,
            "annular stop needs outer diameter > inner diameter >= 0");
}

void ExtendedSource::validate() const {
  require(std::isfinite(size) && size > 0, "source size must be finite and positive");
  require(std::isfinite(length) && length >= 0, "slit length must be finite and >= 0");
  std::ostringstream s;
  s << "source samples must be 1 .. 100000, got " << samples;
  require(samples >= 1 && samples <= 100000, s.str());
}

void SchlierenSetup::validate() const {
  lens.validate();
  cutoff.validate();
  source.validate();
}

bool passesCutoff(const SchlierenSetup& s, const Point2& p) {
  const Cutoff& c = s.cutoff;
  const double r2 = p.u * p.u + p.v * p.v;
  switch (c.shape) {
  case CutoffShape::None:
    return true;
  case CutoffShape::KnifeEdge: {
    const Point2 nrm = edgeNormal(c.angle);
    return nrm.u * p.u + nrm.v * p.v >= knifeOffset(s);
  }
  case CutoffShape::CircularStop:
    return r2 >= 0.25 * c.outerDiameter * c.outerDiameter;
  case CutoffShape::AnnularStop:
    return r2 <= 0.25 * c.innerDiameter * c.innerDiameter ||
           r2 >= 0.25 * c.outerDiameter * c.outerDiameter;
  }
  return true;
}

double beamPassingFraction(const SchlierenSetup& s, const Point2& a, const Point2& b,
                           const Point2& c) {
  if (s.source.excludePartialBeams)
    return passesCutoff(s, a) && passesCutoff(s, b) && passesCutoff(s, c) ? 1.0 : 0.0;
  if (s.cutoff.shape == CutoffShape::None) return 1.0;
  if (s.cutoff.shape == CutoffShape::KnifeEdge) {
    // Signed distances to the edge are linear over the triangle: the open part's
    // area follows from them in closed form.
    const Point2 nrm = edgeNormal(s.cutoff.angle);
    const double d = knifeOffset(s);
    double q[3] = {nrm.u * a.u + nrm.v * a.v - d, nrm.u * b.u + nrm.v * b.v - d,
                   nrm.u * c.u + nrm.v * c.v - d};
    const int open = (q[0] >= 0) + (q[1] >= 0) + (q[2] >= 0);
    if (open == 3) return 1.0;
    if (open == 0) return 0.0;
    // The lone vertex on one side, and the fraction of the triangle beyond it.
    const bool loneOpen = open == 1;
    int k = 0;
    while ((q[k] >= 0) != loneOpen)
      ++k;
    const double s0 = q[k], s1 = q[(k + 1) % 3], s2 = q[(k + 2) % 3];
    const double corner = s0 * s0 / ((s0 - s1) * (s0 - s2));
    return loneOpen ? corner : 1.0 - corner;
  }
  // Stops: 15 points on a barycentric lattice (approximate for straddling beams).
  int pass = 0, total = 0;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; i + j <= 4; ++j) {
      const double wa = (i + 1.0 / 3.0) / (4.0 + 1.0), wb = (j + 1.0 / 3.0) / (4.0 + 1.0);
      const double wc = 1.0 - wa - wb;
      pass += passesCutoff(s, {wa * a.u + wb * b.u + wc * c.u, wa * a.v + wb * b.v + wc * c.v});
      ++total;
    }
  return double(pass) / total;
}

double transmittedFraction(const SchlierenSetup& s, const Point2& shift) {
  const Cutoff& c = s.cutoff;
  const double h = s.source.size;
  const bool slit = s.source.shape == SourceShape::Slit;
  const Point2 nrm = edgeNormal(c.angle), e = edgeDirection(c.angle);
  const double sn = nrm.u * shift.u + nrm.v * shift.v, se = e.u * shift.u + e.v * shift.v;
  const double dist = std::hypot(shift.u, shift.v), rho = 0.5 * h;
  // Area of the shifted source image inside a disc of radius R about the focal point.
  auto inDisc = [&](double R) {
    if (R <= 0) return 0.0;
    if (!slit) return diskLensArea(rho, R, dist) / (kPi * rho * rho);
    const double w = s.source.slitLength();
    return rectDiskArea(se - 0.5 * w, sn - 0.5 * h, se + 0.5 * w, sn + 0.5 * h, R) / (w * h);
  };
  switch (c.shape) {
  case CutoffShape::None:
    return 1.0;
  case CutoffShape::KnifeEdge: {
    const double d = knifeOffset(s);
    if (slit) return std::clamp((0.5 * h + sn - d) / h, 0.0, 1.0);
    return segmentFraction((d - sn) / rho);
  }
  case CutoffShape::CircularStop:
    return std::clamp(1.0 - inDisc(0.5 * c.outerDiameter), 0.0, 1.0);
  case CutoffShape::AnnularStop:
    return std::clamp(1.0 - inDisc(0.5 * c.outerDiameter) + inDisc(0.5 * c.innerDiameter), 0.0,
                      1.0);
  }
  return 1.0;
}

std::vector<Point2> sourceSamples(const SchlierenSetup& s) {
  const int N = s.source.samples;
  const double h = s.source.size;
  std::vector<Point2> pts;
  pts.reserve(std::size_t(N));
  if (s.source.shape == SourceShape::Circle) {
    const double golden = kPi * (3.0 - std::sqrt(5.0)), rho = 0.5 * h;
    for (int k = 0; k < N; ++k) {
      const double r = rho * std::sqrt((k + 0.5) / N), th = k * golden;
      pts.push_back({r * std::cos(th), r * std::sin(th)});
    }
    return pts;
  }
  // A knife edge only sees offsets across it: all samples go into rows there.
  const double w = s.source.slitLength();
  const int cols = s.cutoff.shape == CutoffShape::KnifeEdge
                       ? 1
                       : std::max(1, int(std::lround(std::sqrt(N * w / h))));
  const int rows = std::max(1, N / cols);
  const Point2 nrm = edgeNormal(s.cutoff.angle), e = edgeDirection(s.cutoff.angle);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const double a = ((i + 0.5) / cols - 0.5) * (cols > 1 ? w : 0.0),
                   b = ((j + 0.5) / rows - 0.5) * h;
      pts.push_back({a * e.u + b * nrm.u, a * e.v + b * nrm.v});
    }
  return pts;
}

double diskLensArea(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  if (d <= std::fabs(r1 - r2)) return kPi * std::min(r1, r2) * std::min(r1, r2);
  const double a1 = std::acos(std::clamp((d * d + r1 * r1 - r2 * r2) / (2 * d * r1), -1.0, 1.0));
  const double a2 = std::acos(std::clamp((d * d + r2 * r2 - r1 * r1) / (2 * d * r2), -1.0, 1.0));
  const double k = std::max(0.0, (-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2));
  return r1 * r1 * a1 + r2 * r2 * a2 - 0.5 * std::sqrt(k);
}

double rectDiskArea(double x0, double y0, double x1, double y1, double R) {
  const double a = std::max(x0, -R), b = std::min(x1, R);
  if (!(b > a) || !(y1 > y0)) return 0.0;
  // Integrate the clipped chord length over x, piece by piece between the x
  // where a rectangle side meets the circle; on each piece the bounds are a
  // constant or +-sqrt(R^2 - x^2), whose antiderivative is known.
  double cuts[8] = {a, b};
  int n = 2;
  for (double y : {y0, y1})
    if (std::fabs(y) < R) {
      const double x = std::sqrt(R * R - y * y);
      for (double c : {-x, x})
        if (c > a && c < b) cuts[n++] = c;
    }
  for (int i = 1; i < n; ++i) // insertion sort of at most 6 values
    for (int j = i; j > 0 && cuts[j - 1] > cuts[j]; --j)
      std::swap(cuts[j - 1], cuts[j]);
  auto S = [R](double x) { // integral of sqrt(R^2 - x^2)
    const double q = std::clamp(x / R, -1.0, 1.0);
    return 0.5 * (x * std::sqrt(std::max(0.0, R * R - x * x)) + R * R * std::asin(q));
  };
  double area = 0;
  for (int k = 0; k + 1 < n; ++k) {
    const double p = cuts[k], q = cuts[k + 1];
    if (!(q > p)) continue;
    const double m = 0.5 * (p + q), sm = std::sqrt(std::max(0.0, R * R - m * m));
    const bool topIsCircle = sm<y1, bottomIsCircle = -sm> y0;
    const double top = topIsCircle ? sm : y1, bottom = bottomIsCircle ? -sm : y0;
    if (!(top > bottom)) continue;
    const double up = topIsCircle ? S(q) - S(p) : y1 * (q - p);
    const double down = bottomIsCircle ? -(S(q) - S(p)) : y0 * (q - p);
    area += up - down;
  }
  return area;
}

} // namespace schlieren
