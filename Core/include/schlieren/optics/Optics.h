#pragma once
// The schlieren bench after the test section: a schlieren head (ideal or thick
// lens) focusing the light onto a cutoff (knife edge, circular or annular stop)
// in its focal plane, an extended source (slit or circle) whose image sits on
// that cutoff, and a camera focused on the test section. The cutoffs' shapes
// are types of their own (Cutoff.h).
//
// Coordinates on the cutoff plane are image axes (u, v) in metres, relative to
// the lens axis' focal point: an undisturbed ray of the centre of the source
// lands at (0, 0); a deflection eps moves it by f2 eps (f2 the focal length).
#include "schlieren/optics/Cutoff.h"
#include "schlieren/sensor/Rasterizer.h"
#include "schlieren/support/Vec3.h"

#include <vector>

namespace schlieren {

enum class LensModel {
  Ideal, // paraxial: cutoff-plane point = f2 x slope, whatever the ray height
  Thick, // two spherical glass surfaces traced by vector Snell's law
};

struct SchlierenLens {
  LensModel model = LensModel::Ideal;
  double focalLength = 1.0; // m, the ideal lens's; a thick lens's follows from its surfaces
  double distance = 1.0;    // m, from the medium's mid-plane to the lens (its first vertex)
  double aperture = 0.0;    // clear diameter, m; 0 for none
  // Thick lens: signed radii (positive: centre of curvature after the vertex, in
  // the light's direction), centre thickness and glass index. Radii 0 mean a
  // symmetric biconvex lens with the ideal focal length (R = 2 (n - 1) f).
  double radius1 = 0, radius2 = 0, thickness = 0.01, glassIndex = 1.5;

  // Resolved radii (applies the biconvex default).
  double frontRadius() const;
  double backRadius() const;
  // Thick-lens (lensmaker's) focal length, or focalLength for the ideal lens.
  double effectiveFocalLength() const;
  // Axial distance from the first vertex to the paraxial focal plane (the cutoff).
  double cutoffDistance() const;
  void validate() const;

  // Thick lens: the diameter at which its two surfaces meet (or a hemisphere
  // ends), beyond which there is no glass; +inf for the ideal lens.
  double clearDiameter() const;
  // The lens must sit outside the medium: distance > half the medium's depth
  // along the light (m). Throws naming LensDistance.
  void checkPlacement(double mediumHalfDepth) const;
  // The glass must cover the light that reaches it, a disc of `lightDiameter`
  // (m) about the axis, unless the aperture clips the light inside the glass on
  // purpose. Throws naming LensThickness, LensRadius1/2 and the two diameters.
  void checkCoverage(double lightDiameter) const;
};

// A ray in the lens frame: z along the light from the medium's mid-plane, (x, y)
// = image (u, v) relative to the lens axis. Returns false if the ray misses the
// aperture or is totally reflected inside the glass; else its cutoff-plane point.
bool toCutoffPlane(const SchlierenLens& lens, const Vec3& position, const Vec3& direction,
                   Point2& cutoffPoint);

enum class SourceModel {
  Analytic, // trace once; attenuate each beam by the exact passing fraction of its shifted source
            // image
  Sampled,  // trace many slightly tilted collimated directions; a beam passes only if its vertices
            // do
};

struct ExtendedSource {
  SourceShape shape = SourceShape::Slit;
  // Size of the source's image on the cutoff plane, m: the slit's height
  // (across the knife edge) or the circle's diameter. Its angular size seen from
  // the schlieren head is size / f2 (rad).
  double size = 1e-3;
  double length = 0.0; // slit image length along the edge, m; 0 for 10 x size
  SourceModel model = SourceModel::Analytic;
  int samples = 256; // sampled model: directions
  // Sampled model: the method paper drops every beam with a blocked vertex,
  // which darkens by O(beam size x source-image gradient). By default a beam
  // passes the fraction of its cutoff-plane triangle on the open side instead.
  bool excludePartialBeams = false;
  double slitLength() const { return length > 0 ? length : 10.0 * size; }
  void validate() const;
};

struct SchlierenSetup {
  SchlierenLens lens;
  Cutoff cutoff;
  ExtendedSource source;
  void validate() const; // also rejects analytic combinations with no closed form
};

// The cutoff resolved for the bench's source image (validates both). Resolve
// once before tracing.
ResolvedCutoff resolveCutoff(const SchlierenSetup& s);

// Exact fraction of the source image, displaced by `shift` on the cutoff plane,
// that passes the cutoff (the analytic source model). Resolves the cutoff on
// every call: for many points use resolveCutoff(s).passing(shift).
double transmittedFraction(const SchlierenSetup& s, const Point2& shift);

// Points spread evenly over the source image (cutoff-plane offsets, m):
// a stratified grid over the slit (rows across the edge; rows only where the
// cutoff varies only across it), a sunflower over the circle.
std::vector<Point2> sourceSamples(const ExtendedSource& source, const ResolvedCutoff& cutoff);

} // namespace schlieren
