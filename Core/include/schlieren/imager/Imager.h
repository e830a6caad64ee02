#pragma once
// The film-plane imager: collimated light as a conforming mesh of triangular
// beams over the aperture, each vertex traced through the medium and carried
// to the focus plane, each beam sensed by exact area-weighted rasterisation
// (a beam of source area A_src landing on A_det deposits A_src / |A_det|;
// undisturbed light = 1). This header holds the film's image, layout, budget
// and work estimate; ImagerImpl.h the render's steps; RenderSkeleton.h their
// order; the modes (modes/) what differs.
#include "schlieren/beams/BeamMesh.h"
#include "schlieren/beams/BeamRefinement.h"
#include "schlieren/imager/ImagerSettings.h"
#include "schlieren/medium/DeflectionColumns.h"
#include "schlieren/optics/Optics.h"
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/sensor/Rasterizer.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace schlieren {

// What a render will trace, estimated before it starts: each ray is taken to
// cross the medium's box along the view in steps of trace.stepSize times
// its stepScale along the view (the first and largest step of adaptive
// traces; quiet bricks make it less).
struct RenderWork {
  // A ray's launch, landing and deposit cost about as much as this many
  // steps (fitted on sampled-source renders on one core: 6.6 us a vertex and
  // direction beside 0.15 us a step), which is what 100000 source samples of
  // a shallow volume spend their time on.
  static constexpr double kLaunchSteps = 40;
  double vertexRays = 0;  // beam-mesh vertices, traced once per source direction
  double directions = 1;  // source directions (the sampled source's samples)
  double mapRays = 0;     // source-map rays, one per pixel
  double path = 0;        // m, the box's depth along the view
  double step = 0;        // m, a step along the view
  double stepsPerRay = 0; // path / step, at least 1
  double rays() const { return vertexRays * directions + mapRays; }
  // Every ray's steps and its launch.
  double steps() const { return rays() * (stepsPerRay + kLaunchSteps); }
};
RenderWork estimateWork(const ShadowgraphConfig& config, const std::array<double, 4>& film,
                        const Box& bounds, int directions);

// Refuses, before anything large is allocated, a render over `film` through
// a medium in `bounds` that is not finite, whose pixels lie outside 1e-100 ..
// 1e100 m, or that needs more memory than this machine has or more than
// config.maxRaySteps steps. The messages name ImageResolution,
// BeamSubdivision, SourceSamples and StepSize with their amounts.
void checkRenderBudget(const ShadowgraphConfig& config, const std::array<double, 4>& film,
                       const Box& bounds, int directions);

// Refuses, before the beam mesh is built, light launched over `launched`
// (wider than the film when light from around it can land on it: a zoomed
// ImageWindow, a strong deflection) at the film's mesh edge, when its rays
// need more memory than this process may have or more than
// config.maxRaySteps steps. The message names ImageWindow, ImageResolution
// and BeamSubdivision with the amounts.
void checkLaunchBudget(const ShadowgraphConfig& config, const std::array<double, 4>& film,
                       const std::array<double, 4>& launched, const Box& bounds, int directions);

// The per-ray step limit a render traces with: trace.maxSteps, lowered for
// large renders to each ray's share of the budget but never below 64 times
// its estimated steps (and 1024). A ray that reaches it is Failed, so a few
// rays that stall (adaptive steps at their floor) cannot hold the render.
std::uint32_t perRayStepLimit(const ShadowgraphConfig& config, const RenderWork& work);

// Where the light went, in units of source irradiance x m^2 (I_src = 1):
// source = sensed + outside + blocked + failed + lost to round-off.
struct PowerBudget {
  double source = 0;  // all beams of the mesh
  double sensed = 0;  // deposited on the film's pixels (fill factor < 1: reaching them)
  double outside = 0; // landed on the focus plane outside the film
  double blocked = 0; // stopped by a cutoff or stop (or by the shadowgraph's optics)
  double failed = 0;  // beams with a vertex whose trace failed (non-finite, reversed, step limit)
  double lost = 0;    // beams with a vertex outside the lens aperture or totally reflected
};

struct ShadowgraphImage {
  int width = 0, height = 0;
  std::array<int, 2> axes{0, 1};       // world axes of image u and v
  std::array<double, 2> origin{0, 0};  // world (u, v) of pixel (0, 0)'s centre, m
  std::array<double, 2> spacing{1, 1}; // pixel size, m
  double planeCoordinate = 0;          // focus plane position along the view axis, m
  std::vector<double> irradiance;      // width x height, u fastest; undisturbed light = 1
  // Colour Wheel cutoff only: 3 per pixel, the RGB irradiance (each beam's
  // power times its colour, deposited as irradiance is); colour / irradiance
  // is the mean colour of the light on the pixel.
  std::vector<double> colour;
  // Background-oriented schlieren only: the background without the medium.
  std::vector<double> referenceIrradiance;
  std::array<double, 4> launched{}; // the source-plane rectangle light was launched over
  // Source-plane map at the pixel centres (empty unless sourceMap):
  std::vector<double> deflection;            // 2 per pixel: angles towards +u and +v, rad
  std::vector<double> opticalPathDifference; // m, against undisturbed ambient light
  PowerBudget power;
  BatchStats vertexRays; // the beam-mesh vertices' trace
  std::size_t beams = 0, vertices = 0;
  std::size_t foldedBeams = 0; // beams turned over on the film (past a caustic)
  std::size_t tracedRays = 0;  // beam-mesh vertex rays, all passes and refinement rounds
  int refinementLevels = 0;    // the deepest refinement level a beam reached
  // Beams the refinement's ray budget (steps, memory) left over the tolerance
  // and under the level cap, and that budget of new rays per pass (0: none left).
  std::size_t unrefinedBeams = 0;
  double refinementBudget = 0;
  // Interferometry: beams on the film whose fringes the pixels alias (the
  // path, tilt included, changing by over half a wave across a pixel), and
  // the largest change across a pixel, in waves.
  std::size_t aliasedFringeBeams = 0;
  double fringeWavesPerPixel = 0;
  // A perturbed sampled source: over the check direction's vertices, the
  // largest distance between the predicted and the traced exit ray on the
  // film (pixels) and on the cutoff plane (in units of the source image's
  // extent); vertices whose rays did not all leave the medium, traced per
  // direction instead. NaN: not perturbed.
  double perturbationFilmError = std::nan(""), perturbationCutoffError = std::nan("");
  std::size_t perturbationTracedVertices = 0;
  bool cancelled = false;
};

// Where a render's outputs lie, in world metres: the film's pixels on the focus
// plane and the source-plane map's on the entry face, on the same (u, v) grid.
// One function for the render and for announcing the outputs before it.
struct ImageLayout {
  std::array<int, 2> axes{0, 1};          // world axes of image u and v
  int axis = 2;                           // world axis of the light
  std::array<double, 4> window{};         // film rectangle (u0, v0, u1, v1)
  std::array<double, 2> origin{0, 0};     // (u, v) of pixel (0, 0)'s centre
  std::array<double, 2> spacing{1, 1};    // pixel size
  std::array<int, 2> pixels{1, 1};        // pixels along u and v
  double focusPlane = 0, sourcePlane = 0; // positions along the light's axis
  double lightDiameter = 0; // diagonal of the launched light (window and margin), lens axis centred
};
// Throws InvalidInput for a window of zero size, a view axis outside 0 .. 2
// or fewer than 1 pixel per side.
ImageLayout imageLayout(const Box& mediumBounds, const ShadowgraphConfig& config);

// The farthest a ray can land on the focus plane from the point where it was
// launched, through a medium `depth` metres deep along the light in which the
// integral of |grad n| / n along its path is at most `deflection` (rad), with
// the focus plane `screenDistance` from the mid-plane: the ray's slope stays
// below sigma ~ deflection, so it moves at most sigma (depth + |screenDistance
// - depth / 2|). INFINITY when there is no bound, or it would allow
// deflections of 0.25 rad or more.
double displacementBound(double deflection, double depth, double screenDistance);

// Where to launch light: the source-plane rectangle (u0, v0, u1, v1) holding
// every point whose light can land in the window, grown by `marginPixels`
// pixels. Light outside the medium's projection travels straight, so that is
// the window and the part of the medium's projection within `displacement` of
// it; INFINITY takes the whole projection. The margin is in the smaller pixel
// side (the beam mesh's scale) on both axes.
std::array<double, 4> launchWindow(const Box& mediumBounds, const ImageLayout& layout,
                                   double displacement, double marginPixels);

// Per tile of `columns` (u fastest), the farthest a ray launched there along
// the view axis can land from its launch point on the plane at `focusPlane`
// (world position along columns.axis), m: the displacement integrated layer
// by layer from the gradients the ray can meet (LaunchRegion.cpp says why it
// holds). All INFINITY where there is no bound (n may reach 0, or deflections
// of 0.25 rad or more).
std::vector<double> columnDisplacements(const DeflectionColumns& columns, double focusPlane);

// The same along each image axis and sign, per tile {towards -u, -v, +u, +v}
// for light travelling towards +axis (or -axis): from the columns' signed
// bounds where they have them (at most columnDisplacements), else
// columnDisplacements on every side.
std::vector<std::array<double, 4>> columnSideDisplacements(const DeflectionColumns& columns,
                                                           double focusPlane,
                                                           bool negativeDirection = false);

// launchWindow from a medium's columns: the window and every tile of the
// medium's projection whose light can land in it, grown by `marginPixels`.
std::array<double, 4> columnLaunchWindow(const DeflectionColumns& columns, const Box& mediumBounds,
                                         const ImageLayout& layout, double marginPixels,
                                         bool negativeDirection = false);

// Throws InvalidInput when the schlieren lens cannot take this render's light:
// placed inside the medium, or a thick lens narrower than the light.
void checkLensFits(const SchlierenLens& lens, const Box& mediumBounds,
                   const ShadowgraphConfig& config);

} // namespace schlieren

#include "schlieren/imager/ImagerImpl.h"
