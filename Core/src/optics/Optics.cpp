#include "schlieren/optics/Optics.h"
#include "support/Describe.h"

#include "schlieren/optics/Snell.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace schlieren {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidInput(what);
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
  const auto got = [](double v) { return ", got " + detail::formatValue(v); };
  require(std::isfinite(focalLength) && focalLength > 0,
          "schlieren focal length (FocalLength) must be finite and > 0 m" + got(focalLength));
  require(std::isfinite(distance) && distance > 0,
          "schlieren lens distance (LensDistance) must be finite and > 0 m" + got(distance));
  require(std::isfinite(aperture) && aperture >= 0,
          "lens aperture (LensAperture) must be finite and >= 0 m" + got(aperture));
  if (model == LensModel::Thick) {
    require(std::isfinite(glassIndex) && glassIndex > 1.0,
            "lens glass index (GlassIndex) must be finite and > 1 for a Thick lens" +
                got(glassIndex));
    require(std::isfinite(thickness) && thickness > 0,
            "lens thickness (LensThickness) must be finite and > 0 m for a Thick lens" +
                got(thickness));
    require(std::isfinite(radius1) && std::isfinite(radius2),
            "lens radii (LensRadius1, LensRadius2) must be finite, got " +
                detail::formatValue(radius1) + " and " + detail::formatValue(radius2));
    const double f = effectiveFocalLength();
    std::ostringstream s;
    s << "thick lens (R1 = " << frontRadius() << ", R2 = " << backRadius() << ", t = " << thickness
      << ") does not converge light (focal length " << f << ")";
    require(std::isfinite(f) && f > 0, s.str());
  }
}

namespace {

// Axial height of a spherical surface of signed radius R above its vertex at
// distance y from the axis (y <= |R|).
double sag(double R, double y) {
  return R - std::copysign(std::sqrt(std::max(0.0, R * R - y * y)), R);
}

// x > 0 to 4 significant digits, rounded up or down: printed advice that holds.
double rounded(double x, bool up) {
  const double p = std::pow(10.0, std::floor(std::log10(x)) - 3);
  return (up ? std::ceil(x / p) : std::floor(x / p)) * p;
}

} // namespace

double SchlierenLens::clearDiameter() const {
  if (model == LensModel::Ideal) return INFINITY;
  // The surfaces, spheres about c1 and c2 on the axis (first vertex at z = 0),
  // meet at most on one circle; the glass ends there if that circle lies on
  // the halves of both spheres that hold their vertices, else where the
  // smaller hemisphere ends.
  const double R1 = frontRadius(), R2 = backRadius(), c1 = R1, c2 = thickness + R2;
  const double rim = std::min(std::fabs(R1), std::fabs(R2));
  if (c1 == c2) return 2.0 * rim;
  const double z = 0.5 * (c1 + c2) + (R1 * R1 - R2 * R2) / (2.0 * (c2 - c1));
  const double y2 = R1 * R1 - (z - c1) * (z - c1);
  const bool onBoth = R1 * (z - c1) <= 0 && R2 * (z - c2) <= 0;
  return 2.0 * (y2 > 0 && onBoth ? std::min(std::sqrt(y2), rim) : rim);
}

void SchlierenLens::checkPlacement(double mediumHalfDepth) const {
  if (distance > mediumHalfDepth) return;
  std::ostringstream s;
  s << "LensDistance (from the volume's mid-plane to the schlieren lens) must be > "
    << mediumHalfDepth << " m, half the volume's depth along the light, got "
    << detail::formatValue(distance) << " m: the lens would sit inside the volume";
  throw InvalidInput(s.str());
}

void SchlierenLens::checkCoverage(double lightDiameter) const {
  const double clear = clearDiameter();
  if (!(clear < lightDiameter)) return;
  if (aperture > 0 && aperture <= clear) return; // clips the light on purpose
  const double y = 0.5 * lightDiameter, R1 = frontRadius(), R2 = backRadius();
  std::ostringstream s;
  s << "the thick lens is only " << clear
    << " m across (where its surfaces meet: LensRadius1 = " << R1 << " m, LensRadius2 = " << R2
    << " m, LensThickness = " << thickness << " m), the light on it " << lightDiameter
    << " m (the image window's diagonal and its margin): ";
  if (y < std::min(std::fabs(R1), std::fabs(R2)))
    s << "make LensThickness at least " << rounded(sag(R1, y) - sag(R2, y), true) << " m, or ";
  s << "use flatter surfaces (larger |LensRadius1|, |LensRadius2|, or a longer FocalLength for "
       "the default radii), or set LensAperture to at most "
    << rounded(clear, false) << " m to clip the light on purpose";
  throw InvalidInput(s.str());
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

ResolvedCutoff resolveCutoff(const SchlierenSetup& s) {
  s.source.validate();
  SourceImage image;
  image.shape = s.source.shape;
  image.size = s.source.size;
  image.length = s.source.slitLength();
  image.frame = EdgeFrame(s.cutoff.angle);
  return ResolvedCutoff(s.cutoff, image);
}

double transmittedFraction(const SchlierenSetup& s, const Point2& shift) {
  return resolveCutoff(s).passing(shift);
}

std::vector<Point2> sourceSamples(const ExtendedSource& source, const ResolvedCutoff& cutoff) {
  const int N = source.samples;
  const double h = source.size;
  std::vector<Point2> pts;
  pts.reserve(std::size_t(N));
  if (source.shape == SourceShape::Circle) {
    const double golden = kPi * (3.0 - std::sqrt(5.0)), rho = 0.5 * h;
    for (int k = 0; k < N; ++k) {
      const double r = rho * std::sqrt((k + 0.5) / N), th = k * golden;
      pts.push_back({r * std::cos(th), r * std::sin(th)});
    }
    return pts;
  }
  // A cutoff that only sees offsets across the edge gets all samples in rows.
  const double w = source.slitLength();
  const int cols = cutoff.acrossOnly() ? 1 : std::max(1, int(std::lround(std::sqrt(N * w / h))));
  const int rows = std::max(1, N / cols);
  const EdgeFrame& f = cutoff.source().frame;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const double a = ((i + 0.5) / cols - 0.5) * (cols > 1 ? w : 0.0),
                   b = ((j + 0.5) / rows - 0.5) * h;
      pts.push_back({a * f.along.u + b * f.normal.u, a * f.along.v + b * f.normal.v});
    }
  return pts;
}
} // namespace schlieren
