#pragma once
// Cutoffs in the focal plane of the schlieren head, one type per shape.
//
// The user describes a cutoff with the plain `Cutoff` struct (BenchSettings.h);
// before tracing
// it is resolved once into the type of its shape (`ResolvedCutoff`), which
// holds what tracing needs precomputed (the knife edge's offset and normal, the
// stops' squared radii). Every shape type offers:
//   kShape, kName      its enum value and the name users see;
//   check(cutoff)      throws InvalidInput naming the offending property;
//   transmission(p)    the share of light passing at a cutoff-plane point, 0 .. 1;
//   passing(shift)     the exact share of the source image, centred at `shift`,
//                      that passes (the analytic source model);
//   beam(a, b, c)      the share of a beam triangle with these vertices that
//                      passes (the sampled source model);
//   kAcrossOnly        true if transmission varies only across the edge normal.
// A new shape is one more type here, listed in `CutoffType` in enum order.
#include "schlieren/optics/BenchSettings.h"
#include "schlieren/support/Point2.h"

#include <array>
#include <cstddef>
#include <variant>
#include <vector>

namespace schlieren {

// The edge's direction and its normal, normal = (-sin angle, cos angle). A knife
// edge covers the side towards -normal; a slit's height runs along the normal.
struct EdgeFrame {
  Point2 along, normal;
  explicit EdgeFrame(double angle);
  double across(const Point2& p) const { return normal.u * p.u + normal.v * p.v; }
  double alongEdge(const Point2& p) const { return along.u * p.u + along.v * p.v; }
};

// The undisturbed source image on the cutoff plane, centred on the focal point.
struct SourceImage {
  SourceShape shape = SourceShape::Slit;
  double size = 1e-3;   // m: the slit's height (across the edge) or the circle's diameter
  double length = 1e-2; // m: the slit's length along the edge
  EdgeFrame frame{0.0};
  // Share of the image, centred at `shift`, inside the disc of radius R about
  // the focal point.
  double shareInDisc(const Point2& shift, double R) const;
};

namespace cutoffs {

struct None {
  static constexpr CutoffShape kShape = CutoffShape::None;
  static constexpr const char* kName = "None";
  static constexpr bool kAcrossOnly = false;
  static void check(const Cutoff&) {}
  None() = default;
  None(const Cutoff&, const SourceImage&) {}
  double transmission(const Point2&) const { return 1.0; }
  double passing(const Point2&) const { return 1.0; }
  double beam(const Point2&, const Point2&, const Point2&) const { return 1.0; }
};

// Placed along its normal so that it covers blockedFraction of the undisturbed
// source image.
class KnifeEdge {
public:
  static constexpr CutoffShape kShape = CutoffShape::KnifeEdge;
  static constexpr const char* kName = "Knife Edge";
  static constexpr bool kAcrossOnly = true;
  static void check(const Cutoff& c);
  KnifeEdge(const Cutoff& c, const SourceImage& source);
  // Signed distance of p from the edge, positive on the open side: the one
  // statement of which side the edge covers.
  double clearance(const Point2& p) const { return source_.frame.across(p) - offset_; }
  double offset() const { return offset_; }
  double transmission(const Point2& p) const { return clearance(p) >= 0 ? 1.0 : 0.0; }
  double passing(const Point2& shift) const;
  // Exact when the beam maps affinely onto the cutoff plane.
  double beam(const Point2& a, const Point2& b, const Point2& c) const;

private:
  SourceImage source_;
  double offset_;
};

// Opaque disc of diameter outerDiameter about the focal point (dark field).
class CircularStop {
public:
  static constexpr CutoffShape kShape = CutoffShape::CircularStop;
  static constexpr const char* kName = "Circular Stop";
  static constexpr bool kAcrossOnly = false;
  static void check(const Cutoff& c);
  CircularStop(const Cutoff& c, const SourceImage& source);
  double transmission(const Point2& p) const {
    return p.u * p.u + p.v * p.v >= outer2_ ? 1.0 : 0.0;
  }
  double passing(const Point2& shift) const;
  // The mean transmission over 15 points spread over the triangle.
  double beam(const Point2& a, const Point2& b, const Point2& c) const;

private:
  SourceImage source_;
  double outer_, outer2_; // radius and squared radius
};

// Opaque ring between innerDiameter and outerDiameter about the focal point.
class AnnularStop {
public:
  static constexpr CutoffShape kShape = CutoffShape::AnnularStop;
  static constexpr const char* kName = "Annular Stop";
  static constexpr bool kAcrossOnly = false;
  static void check(const Cutoff& c);
  AnnularStop(const Cutoff& c, const SourceImage& source);
  double transmission(const Point2& p) const {
    const double r2 = p.u * p.u + p.v * p.v;
    return r2 <= inner2_ || r2 >= outer2_ ? 1.0 : 0.0;
  }
  double passing(const Point2& shift) const;
  double beam(const Point2& a, const Point2& b, const Point2& c) const; // 15 points

private:
  SourceImage source_;
  double inner_, outer_, inner2_, outer2_;
};

// Transmission 0.5 + (across the edge) / gradedWidth, held to 0 .. 1: centred
// on the undisturbed source image, rising towards the edge's normal, so that
// the response stays linear while the shifted image lies inside the ramp.
class GradedFilter {
public:
  static constexpr CutoffShape kShape = CutoffShape::GradedFilter;
  static constexpr const char* kName = "Graded Filter";
  static constexpr bool kAcrossOnly = true;
  static void check(const Cutoff& c);
  GradedFilter(const Cutoff& c, const SourceImage& source);
  double level(const Point2& p) const { return 0.5 + source_.frame.across(p) / width_; }
  double transmission(const Point2& p) const;
  // The ramp convolved with the source image, in closed form.
  double passing(const Point2& shift) const;
  // The clamped linear ramp's exact mean over the triangle.
  double beam(const Point2& a, const Point2& b, const Point2& c) const;

private:
  SourceImage source_;
  double width_;
};

// A clear filter (transmission 1) whose colour at a cutoff-plane point p has
// hue atan2(p.v, p.u) (from +u towards +v, red at 0), saturation |p| / radius
// up to 1 at the radius and value 1: undisturbed light stays white.
class ColourWheel {
public:
  static constexpr CutoffShape kShape = CutoffShape::ColourWheel;
  static constexpr const char* kName = "Colour Wheel";
  static constexpr bool kAcrossOnly = false;
  static void check(const Cutoff& c);
  ColourWheel(const Cutoff& c, const SourceImage& source);
  double transmission(const Point2&) const { return 1.0; }
  double passing(const Point2&) const { return 1.0; }
  double beam(const Point2&, const Point2&, const Point2&) const { return 1.0; }
  std::array<double, 3> colour(const Point2& p) const; // RGB, 0 .. 1
  // The mean colour of the source image centred at `shift` (analytic model),
  // by a fixed 48-point quadrature of its area: for a circle 4 rings of equal
  // area times 12 angles, a multiple of 3, so that undisturbed light stays
  // neutral (the three channels are the same ramp 120 degrees apart); for a
  // slit 4 rows across times 12 along.
  std::array<double, 3> meanColour(const Point2& shift) const;
  // A beam's colour in the sampled model: that of its centroid.
  std::array<double, 3> beamColour(const Point2& a, const Point2& b, const Point2& c) const;

private:
  double radius_;
  std::vector<Point2> offsets_; // the quadrature's points of the source image
};

// Mean over a triangle of clamp(L, 0, 1) for L linear with these vertex values.
double clampedLinearMean(double la, double lb, double lc);

} // namespace cutoffs

// All shapes, in the order of CutoffShape's values.
using CutoffType = std::variant<cutoffs::None, cutoffs::KnifeEdge, cutoffs::CircularStop,
                                cutoffs::AnnularStop, cutoffs::GradedFilter, cutoffs::ColourWheel>;
constexpr int kCutoffShapeCount = int(std::variant_size_v<CutoffType>);

// The name users see for a shape (ParaView's list), "unknown" outside the enum.
const char* cutoffName(CutoffShape shape);
inline const char* cutoffName(int shape) {
  return cutoffName(static_cast<CutoffShape>(shape));
}

// A cutoff resolved for one source image: validated, with its shape's type
// chosen and precomputed. Hot loops call visit() once and use the shape's
// members directly, so nothing is dispatched per beam.
class ResolvedCutoff {
public:
  ResolvedCutoff(const Cutoff& cutoff, const SourceImage& source);
  template <class F> decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), type_);
  }
  CutoffShape shape() const { return CutoffShape(type_.index()); }
  const SourceImage& source() const { return source_; }
  bool acrossOnly() const;
  // Per-call dispatch, for single queries.
  double transmission(const Point2& p) const;
  double passing(const Point2& shift) const;
  double beam(const Point2& a, const Point2& b, const Point2& c) const;

private:
  SourceImage source_;
  CutoffType type_;
};

// The sampled model's share of a beam. With `excludePartial` (the method
// paper's rule) a beam passes only as much as its least transmitted vertex.
template <class Shape>
double beamShare(const Shape& s, const Point2& a, const Point2& b, const Point2& c,
                 bool excludePartial) {
  if (!excludePartial) return s.beam(a, b, c);
  const double ta = s.transmission(a), tb = s.transmission(b), tc = s.transmission(c);
  return ta < tb ? (ta < tc ? ta : tc) : (tb < tc ? tb : tc);
}

// Geometry helpers, exposed for tests.
double diskLensArea(double r1, double r2, double distance); // area of two discs' overlap
double rectDiskArea(double x0, double y0, double x1, double y1, double radius); // disc at origin

} // namespace schlieren
