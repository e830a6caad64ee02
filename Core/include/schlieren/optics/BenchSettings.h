#pragma once
// The schlieren bench as a user sets it: the cutoff, the lens and the
// extended source (what they do is in Cutoff.h and Optics.h).

namespace schlieren {

// The integer values are the VTK filter's and ParaView's CutoffShape.
enum class CutoffShape {
  None,
  KnifeEdge,    // straight edge at `angle`; blocks the side the light is not deflected to
  CircularStop, // opaque disc centred on the focal point (dark field)
  AnnularStop,  // opaque ring between innerDiameter and outerDiameter
  GradedFilter, // transmission ramping linearly across gradedWidth along the edge's normal
  ColourWheel,  // clear colour filter: hue from the shift's direction, see cutoffs::ColourWheel
};

struct Cutoff {
  CutoffShape shape = CutoffShape::KnifeEdge;
  // Knife edge: the edge runs at `angle` (rad) from the image u axis and covers
  // the side towards -(-sin angle, cos angle) (EdgeFrame's normal), so light
  // deflected towards that normal brightens. Angle 0: edge along u, blocking
  // from -v (+v brightens); pi / 2: edge along v, blocking from +u (-u
  // brightens). The graded filter ramps the same way; a slit source is
  // aligned with the edge for every shape.
  double angle = 0.0;
  double blockedFraction = 0.5;                    // of the undisturbed source image, 0 .. 1
  double outerDiameter = 0.0, innerDiameter = 0.0; // stops, m
  double gradedWidth = 2e-3;                       // graded filter's ramp, m
  double colourWheelRadius = 1e-3;                 // colour wheel's full-saturation radius, m
  void validate() const;
};

enum class SourceShape { Slit, Circle };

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

enum class SourceModel {
  Analytic, // trace once; attenuate each beam by the exact passing fraction of its shifted source
            // image
  Sampled,  // trace many slightly tilted collimated directions; a beam passes only if its vertices
            // do
};

// How a sampled source's directions leave the medium.
enum class SourceDirections {
  Traced,    // each direction traced
  Perturbed, // predicted from the centre's and the extreme tilts' traces (PerturbedPasses.h)
};

struct ExtendedSource {
  SourceShape shape = SourceShape::Slit;
  // Size of the source's image on the cutoff plane, m: the slit's height
  // (across the knife edge) or the circle's diameter. Its angular size seen from
  // the schlieren head is size / f2 (rad).
  double size = 1e-3;
  double length = 0.0; // slit image length along the edge, m; 0 for 10 x size
  SourceModel model = SourceModel::Analytic;
  static constexpr int kDefaultSamples = 256;
  int samples = kDefaultSamples; // sampled model: directions
  // Sampled model: the method paper drops every beam with a blocked vertex,
  // which darkens by O(beam size x source-image gradient). By default a beam
  // passes the fraction of its cutoff-plane triangle on the open side instead.
  bool excludePartialBeams = false;
  // Sampled model: Perturbed traces the source's centre and its extreme tilts
  // along u and v only (5 directions, and 1 more to check) and predicts each
  // direction's exit rays quadratically in each tilt, the cross term left out
  // (imager/PerturbedPasses.h).
  SourceDirections directions = SourceDirections::Traced;
  double slitLength() const { return length > 0 ? length : 10.0 * size; }
  void validate() const;
};

struct SchlierenSetup {
  SchlierenLens lens;
  Cutoff cutoff;
  ExtendedSource source;
  void validate() const; // also rejects analytic combinations with no closed form
};

} // namespace schlieren
