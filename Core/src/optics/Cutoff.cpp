#include "schlieren/optics/Cutoff.h"
#include "support/Describe.h"

#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <utility>

namespace schlieren {

namespace {

// Alternative I of CutoffType is the shape with enum value I.
template <std::size_t... I> constexpr bool inEnumOrder(std::index_sequence<I...>) {
  return ((int(std::variant_alternative_t<I, CutoffType>::kShape) == int(I)) && ...);
}
static_assert(inEnumOrder(std::make_index_sequence<kCutoffShapeCount>{}),
              "CutoffType must list the shapes in the order of CutoffShape");

template <std::size_t... I> constexpr auto shapeNames(std::index_sequence<I...>) {
  return std::array<const char*, sizeof...(I)>{std::variant_alternative_t<I, CutoffType>::kName...};
}
constexpr auto kNames = shapeNames(std::make_index_sequence<kCutoffShapeCount>{});

// Runs the static check of the shape with enum value `index`.
template <std::size_t... I>
void checkShape(std::size_t index, const Cutoff& c, std::index_sequence<I...>) {
  ((I == index ? (std::variant_alternative_t<I, CutoffType>::check(c), true) : false) || ...);
}

template <std::size_t... I>
CutoffType makeShape(std::size_t index, const Cutoff& c, const SourceImage& s,
                     std::index_sequence<I...>) {
  CutoffType out;
  ((I == index ? (out.emplace<I>(c, s), true) : false) || ...);
  return out;
}

template <class T> std::string text(const T& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// "Property (what) must be range, got value".
[[noreturn]] void refuse(const char* property, const char* what, const std::string& range,
                         double value, const char* unit = "") {
  std::ostringstream s;
  s << property << " (" << what << ") must be " << range << unit << ", got "
    << detail::formatValue(value) << unit;
  throw InvalidInput(s.str());
}

// Fraction of a unit disc beyond the chord at signed distance t (t in radii).
double segmentFraction(double t) {
  if (t <= -1.0) return 1.0;
  if (t >= 1.0) return 0.0;
  return (std::acos(t) - t * std::sqrt(1.0 - t * t)) / kPi;
}

// The mean transmission over 15 points of a barycentric lattice on the triangle
// (approximate for beams that straddle an edge of the shape).
template <class Shape>
double latticeShare(const Shape& s, const Point2& a, const Point2& b, const Point2& c) {
  double pass = 0;
  int total = 0;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; i + j <= 4; ++j) {
      const double wa = (i + 1.0 / 3.0) / (4.0 + 1.0), wb = (j + 1.0 / 3.0) / (4.0 + 1.0);
      const double wc = 1.0 - wa - wb;
      pass += s.transmission({wa * a.u + wb * b.u + wc * c.u, wa * a.v + wb * b.v + wc * c.v});
      ++total;
    }
  return pass / total;
}

} // namespace

const char* cutoffName(CutoffShape shape) {
  const int k = int(shape);
  return k >= 0 && k < kCutoffShapeCount ? kNames[std::size_t(k)] : "unknown";
}

void Cutoff::validate() const {
  const int k = int(shape);
  if (k < 0 || k >= kCutoffShapeCount) {
    std::string names;
    for (int i = 0; i < kCutoffShapeCount; ++i)
      names += (i ? ", " : "") + text(i) + " " + kNames[std::size_t(i)];
    refuse("CutoffShape", "the cutoff's shape", "one of " + names, k);
  }
  // The angle also orients a slit source, whatever the shape.
  if (!std::isfinite(angle)) refuse("KnifeEdgeAngle", "the knife edge's angle", "finite", angle);
  checkShape(std::size_t(k), *this, std::make_index_sequence<kCutoffShapeCount>{});
}

EdgeFrame::EdgeFrame(double angle)
    : along{std::cos(angle), std::sin(angle)}, normal{-std::sin(angle), std::cos(angle)} {}

double SourceImage::shareInDisc(const Point2& shift, double R) const {
  if (R <= 0) return 0.0;
  const double h = size;
  if (shape == SourceShape::Circle) {
    const double rho = 0.5 * h;
    return diskLensArea(rho, R, std::hypot(shift.u, shift.v)) / (kPi * rho * rho);
  }
  const double w = length, se = frame.alongEdge(shift), sn = frame.across(shift);
  return rectDiskArea(se - 0.5 * w, sn - 0.5 * h, se + 0.5 * w, sn + 0.5 * h, R) / (w * h);
}

namespace cutoffs {

void KnifeEdge::check(const Cutoff& c) {
  if (!(c.blockedFraction >= 0 && c.blockedFraction <= 1))
    refuse("Cutoff", "the share of the source image the knife-edge cutoff covers", "in [0, 1]",
           c.blockedFraction);
}

KnifeEdge::KnifeEdge(const Cutoff& c, const SourceImage& source) : source_(source) {
  const double f = c.blockedFraction, h = source.size;
  if (source.shape == SourceShape::Slit) {
    offset_ = -0.5 * h + f * h;
    return;
  }
  // Circle: solve segmentFraction(t) = 1 - f by bisection (monotone decreasing).
  double lo = -1.0, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (segmentFraction(mid) > 1.0 - f ? lo : hi) = mid;
  }
  offset_ = 0.5 * (lo + hi) * 0.5 * h;
}

double KnifeEdge::passing(const Point2& shift) const {
  const double h = source_.size, open = clearance(shift); // of the image's centre
  if (source_.shape == SourceShape::Slit) return std::clamp((0.5 * h + open) / h, 0.0, 1.0);
  return segmentFraction(-open / (0.5 * h));
}

double KnifeEdge::beam(const Point2& a, const Point2& b, const Point2& c) const {
  // Clearances are linear over the triangle: the open part's area follows from
  // them in closed form.
  const double q[3] = {clearance(a), clearance(b), clearance(c)};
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

void CircularStop::check(const Cutoff& c) {
  if (!(std::isfinite(c.outerDiameter) && c.outerDiameter > 0))
    refuse("StopDiameter", "the circular stop's diameter", "finite and > 0", c.outerDiameter, " m");
}

CircularStop::CircularStop(const Cutoff& c, const SourceImage& source)
    : source_(source), outer_(0.5 * c.outerDiameter),
      outer2_(0.25 * c.outerDiameter * c.outerDiameter) {}

double CircularStop::passing(const Point2& shift) const {
  return std::clamp(1.0 - source_.shareInDisc(shift, outer_), 0.0, 1.0);
}

double CircularStop::beam(const Point2& a, const Point2& b, const Point2& c) const {
  return latticeShare(*this, a, b, c);
}

void AnnularStop::check(const Cutoff& c) {
  const char* what = "annular stop needs outer diameter > inner diameter >= 0";
  if (!(std::isfinite(c.outerDiameter) && c.outerDiameter > 0))
    refuse("StopDiameter", what, "finite and > 0", c.outerDiameter, " m");
  if (!(c.innerDiameter >= 0 && c.innerDiameter < c.outerDiameter))
    refuse("StopInnerDiameter", what, "in [0, StopDiameter = " + text(c.outerDiameter) + ")",
           c.innerDiameter, " m");
}

AnnularStop::AnnularStop(const Cutoff& c, const SourceImage& source)
    : source_(source), inner_(0.5 * c.innerDiameter), outer_(0.5 * c.outerDiameter),
      inner2_(0.25 * c.innerDiameter * c.innerDiameter),
      outer2_(0.25 * c.outerDiameter * c.outerDiameter) {}

double AnnularStop::passing(const Point2& shift) const {
  return std::clamp(1.0 - source_.shareInDisc(shift, outer_) + source_.shareInDisc(shift, inner_),
                    0.0, 1.0);
}

double AnnularStop::beam(const Point2& a, const Point2& b, const Point2& c) const {
  return latticeShare(*this, a, b, c);
}

namespace {
// Mean of max(L, 0) over a triangle with vertex values of L: the corner
// beyond L = 0 is a similar triangle, with L's mean there a third of its peak.
double positiveMean(double la, double lb, double lc) {
  double a = la, b = lb, c = lc; // sorted a <= b <= c
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  if (a >= 0) return (a + b + c) / 3.0;
  if (c <= 0) return 0.0;
  if (b <= 0) return c * c * c / (3.0 * (c - a) * (c - b));
  return (a + b + c) / 3.0 - a * a * a / (3.0 * (b - a) * (c - a)); // mean L + mean (-L)_+
}
} // namespace

double clampedLinearMean(double la, double lb, double lc) {
  return std::clamp(positiveMean(la, lb, lc) - positiveMean(la - 1.0, lb - 1.0, lc - 1.0), 0.0,
                    1.0);
}

void GradedFilter::check(const Cutoff& c) {
  if (!(std::isfinite(c.gradedWidth) && c.gradedWidth > 0))
    refuse("GradedWidth", "the graded filter's ramp width", "finite and > 0", c.gradedWidth, " m");
}

GradedFilter::GradedFilter(const Cutoff& c, const SourceImage& source)
    : source_(source), width_(c.gradedWidth) {}

double GradedFilter::transmission(const Point2& p) const {
  return std::clamp(level(p), 0.0, 1.0);
}

double GradedFilter::passing(const Point2& shift) const {
  const double s = source_.frame.across(shift), W = width_, h = source_.size;
  if (source_.shape == SourceShape::Slit) {
    // The ramp's integral over the slit's image [lo, hi], piece by piece: on
    // the ramp as the width times the mean level (the difference of the
    // integral's ends would cancel to noise on a ramp far wider than the
    // slit), past it as the length.
    const double lo = s - 0.5 * h, hi = s + 0.5 * h;
    const double a = std::max(lo, -0.5 * W), b = std::min(hi, 0.5 * W);
    const double onRamp = b > a ? (b - a) * (0.5 + 0.5 * (a + b) / W) : 0.0;
    const double beyond = std::max(0.0, hi - std::max(lo, 0.5 * W));
    return std::clamp((onRamp + beyond) / h, 0.0, 1.0);
  }
  // Circle: the ramp is the mean over t in the ramp of [across > t], whose
  // share of the disc is segmentFraction; G integrates that in closed form.
  const double rho = 0.5 * h;
  auto G = [](double t) {
    if (t <= -1.0) return t;
    if (t >= 1.0) return 0.0;
    const double q = 1.0 - t * t;
    return (t * std::acos(t) - std::sqrt(q) + q * std::sqrt(q) / 3.0) / kPi;
  };
  return std::clamp(rho / W * (G((0.5 * W - s) / rho) - G((-0.5 * W - s) / rho)), 0.0, 1.0);
}

double GradedFilter::beam(const Point2& a, const Point2& b, const Point2& c) const {
  return clampedLinearMean(level(a), level(b), level(c));
}

void ColourWheel::check(const Cutoff& c) {
  if (!(std::isfinite(c.colourWheelRadius) && c.colourWheelRadius > 0))
    refuse("ColourWheelRadius", "the colour wheel's full-saturation radius", "finite and > 0",
           c.colourWheelRadius, " m");
}

ColourWheel::ColourWheel(const Cutoff& c, const SourceImage& source)
    : radius_(c.colourWheelRadius) {
  constexpr int rings = 4, angles = 12;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < angles; ++j) {
      if (source.shape == SourceShape::Circle) {
        const double r = 0.5 * source.size * std::sqrt((i + 0.5) / rings);
        const double a = 2.0 * kPi * (j + 0.5 * (i % 2)) / angles;
        offsets_.push_back({r * std::cos(a), r * std::sin(a)});
      } else {
        const double across = ((i + 0.5) / rings - 0.5) * source.size;
        const double along = ((j + 0.5) / angles - 0.5) * source.length;
        const EdgeFrame& f = source.frame;
        offsets_.push_back(
            {along * f.along.u + across * f.normal.u, along * f.along.v + across * f.normal.v});
      }
    }
}

std::array<double, 3> ColourWheel::colour(const Point2& p) const {
  const double r = std::hypot(p.u, p.v);
  const double sat = std::min(1.0, r / radius_);
  if (!(sat > 0)) return {1.0, 1.0, 1.0};
  double hue = std::atan2(p.v, p.u) / (2.0 * kPi); // turns
  hue = 6.0 * (hue - std::floor(hue));             // sextants, 0 .. 6
  // HSV with value 1: each channel 1 - sat x (1 - its hue ramp).
  auto channel = [&](double n) {
    const double k = std::fmod(n + hue, 6.0);
    return 1.0 - sat * std::clamp(std::min(k, 4.0 - k), 0.0, 1.0);
  };
  return {channel(5.0), channel(3.0), channel(1.0)};
}

std::array<double, 3> ColourWheel::meanColour(const Point2& shift) const {
  std::array<double, 3> sum{0, 0, 0};
  for (const Point2& o : offsets_) {
    const std::array<double, 3> c = colour({shift.u + o.u, shift.v + o.v});
    for (std::size_t k = 0; k < 3; ++k)
      sum[k] += c[k];
  }
  const double n = double(offsets_.size());
  return {sum[0] / n, sum[1] / n, sum[2] / n};
}

std::array<double, 3> ColourWheel::beamColour(const Point2& a, const Point2& b,
                                              const Point2& c) const {
  return colour({(a.u + b.u + c.u) / 3.0, (a.v + b.v + c.v) / 3.0});
}

} // namespace cutoffs

ResolvedCutoff::ResolvedCutoff(const Cutoff& cutoff, const SourceImage& source) : source_(source) {
  cutoff.validate();
  if (!(std::isfinite(source.size) && source.size > 0 && std::isfinite(source.length) &&
        source.length > 0))
    throw InvalidInput("source image size and length must be finite and positive, got " +
                       text(source.size) + " and " + text(source.length));
  type_ = makeShape(std::size_t(cutoff.shape), cutoff, source_,
                    std::make_index_sequence<kCutoffShapeCount>{});
}

bool ResolvedCutoff::acrossOnly() const {
  return visit([](const auto& s) { return std::decay_t<decltype(s)>::kAcrossOnly; });
}
double ResolvedCutoff::transmission(const Point2& p) const {
  return visit([&](const auto& s) { return s.transmission(p); });
}
double ResolvedCutoff::passing(const Point2& shift) const {
  return visit([&](const auto& s) { return s.passing(shift); });
}
double ResolvedCutoff::beam(const Point2& a, const Point2& b, const Point2& c) const {
  return visit([&](const auto& s) { return s.beam(a, b, c); });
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
