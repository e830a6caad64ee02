#pragma once
// The core's entry point: a scene (what a user asks for, Scene.h) rendered
// from a front end's samples, in the imaging mode the scene names. The core
// checks every setting, the grid, the lens and the memory before anything
// large exists, asks the front end for the refractive index (slab by slab
// where that saves memory), builds the medium and renders. A front end only
// describes its grid, reads its arrays and writes the outputs.
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/Grid.h"
#include "schlieren/medium/ScatteredFit.h"
#include "schlieren/medium/SolidBodies.h"
#include "schlieren/modes/BosSettings.h"
#include "schlieren/scene/Scene.h"
#include "schlieren/support/Progress.h"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace schlieren {

template <class Scalar> class SplineMedium;
template <class M> class DistributedMedium;
class BodyMedium;
class CurvilinearMedium;
class LevelMedium;

// The grid a front end's samples lie on, in metres from `centre` (the
// dataset's bounds' centre, dataset units): a volume far from the origin
// keeps the precision of one near it.
struct SampleGrid {
  bool uniform = true;
  UniformGrid grid;                 // uniform: the samples' placement
  std::array<int, 3> dims{0, 0, 0}; // samples per logical axis
  std::vector<double> points;       // curvilinear: (x, y, z) per sample
  bool reversedI = false;           // curvilinear: i reversed to make the middle cell right-handed
  Box bounds;                       // the dataset's bounds, metres from centre
  std::array<double, 3> centre{0, 0, 0};
  double cellSize = 0; // metres: what step sizes in cells refer to
  std::string kind;    // for messages, e.g. "vtkImageData"
  // Samples scattered over `bounds` (an unstructured or composite mesh): the
  // core reconstructs n on a lattice of its choosing (ScatteredFit.h), which
  // then stands in `grid`; `scatteredSamples` of them.
  bool scattered = false;
  double scatteredSamples = 0;
  double samples() const { return double(dims[0]) * double(dims[1]) * double(dims[2]); }
};

// A front end's data as the core asks for it: the grid the samples lie on,
// then the refractive index at the samples, as the front end reads it from
// its arrays (RefractiveIndex.h does the physics and the checks).
class SceneInput {
public:
  virtual ~SceneInput() = default;
  // The grid, in metres for `lengthScale` metres per dataset unit; throws
  // InvalidInput for a grid the core cannot trace through. Asked for once the
  // settings are checked, before the index.
  virtual SampleGrid describe(double lengthScale) = 0;
  // Whether slab() can give n slab by slab (no volume of doubles).
  virtual bool bySlabs() const = 0;
  // n over slab k in the grid's order (see SplineMedium::SlabSource).
  virtual void slab(int k, double* out, bool rim) = 0;
  // n at every sample in the grid's order; `warning` for the user, or empty.
  virtual std::vector<double> all(std::string& warning) = 0;
  // Doubles per sample all() holds at its peak, n included (memory checks).
  virtual double valuesPerSample() const = 0;
  // Scattered inputs only (SampleGrid::scattered): n at the samples, where
  // they lie and the cells they stand for, in metres from the centre; and
  // per node of `lattice` (point-centred, x fastest) the share of its
  // neighbourhood that cells of the data fill, 0 .. kCoverageFull (where
  // none does, a solid body may be: SolidBodies.h);
  // `warning` for the user (leaves that overlap unblanked), or empty.
  virtual ScatteredSamples scattered(std::string& warning);
  virtual std::vector<std::uint8_t> covered(const UniformGrid& lattice, std::string& warning);
};

// What one render produced: the image and where it lies.
struct RenderOutputs {
  ShadowgraphImage image;
  ImageLayout layout;
  bool cancelled = false;
  // Scattered inputs: the levels n was reconstructed on (1: one lattice),
  // and their samples (the lattice's nodes, or every level's cells).
  int reconstructionLevels = 0;
  double reconstructionSamples = 0;
};

// A scattered input reconstructed on one lattice without solid bodies, as
// the core traces it (a spline of `values` with `ambient` outside): what a
// front end that traces it elsewhere (over ranks) needs.
struct ScatteredLattice {
  const SampleGrid& grid; // the lattice in grid.grid
  const ResolvedScene& plan;
  std::vector<double> values; // n per node, x fastest, gaps filled
  double ambient;
};

struct RenderOptions {
  bool sourceMap = true; // the source-plane map is wanted
  // A scattered input's lattice traced by the front end instead of the core
  // (the film one rank holding it traces, over MPI ranks); null: the core
  // traces it. Levels and solid bodies are always traced by the core.
  std::function<RenderOutputs(ScatteredLattice& lattice)> traceLattice;
  // Reads the file BackgroundImage names (the core reads no image formats);
  // asked for only when the scene's BOS uses it.
  std::function<BackgroundPattern(const std::string& fileName)> readBackground;
  // What the user should be told as it happens (masked samples filled,
  // settings that do not apply, light lost); null: nothing is said.
  std::function<void(const std::string&)> warn;
  void warning(const std::string& text) const {
    if (warn) warn(text);
  }
};

// The scene resolved and checked for a grid: the step sizes in its cells,
// the lens and the memory. `heldSamples` (>= 0): the samples
// this rank holds when it renders a piece; `index` says how they are read.
ResolvedScene planScene(const Scene& scene, const SampleGrid& grid, const SceneInput& index,
                        double heldSamples = -1);

// planScene's checks that need no input, on a nominal 1 m cell (the step
// sizes' unit) centred on the origin: throws InvalidInput naming the first
// setting out of range. What depends on the grid (the lens's fit, the
// memory, the launched mesh) is checked by the render.
void checkSettings(const Scene& scene);

// The whole render on one node: the settings checked, then the grid, the
// lens and the memory, then the index read and the medium built (the grid's
// points freed once it holds them; scattered samples reconstructed on a
// lattice, with their solid bodies), then the trace. Throws InvalidInput
// naming the problem.
RenderOutputs renderScene(const Scene& scene, SceneInput& input, const RenderOptions& options,
                          ProgressObserver* progress = nullptr);

// The render through a medium the front end holds (a rank's piece of a
// distributed one), planned by planScene. The ranks agree on a cancel
// through the medium: `progress` reports only.
RenderOutputs renderThrough(const DistributedMedium<SplineMedium<float>>& medium,
                            const Scene& scene, const ResolvedScene& plan,
                            const RenderOptions& options, ProgressObserver* progress);
// The same with solid bodies in the pieces: a ray that enters one is
// finished (Blocked) on whichever rank it meets it.
RenderOutputs renderThrough(const DistributedMedium<BodyMedium>& medium, const Scene& scene,
                            const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress);

// What the user is told of the gaps a mesh leaves in its lattice (solid
// bodies, gas gaps); empty if none.
std::string gapsWarning(const SolidClassification& gaps, SolidBodies rule);
// The same through a rank's piece of a curvilinear grid (a stretched
// rectilinear one), with one rank's warnings; kind: the grid's, for them.
RenderOutputs renderThrough(const DistributedMedium<CurvilinearMedium>& medium, const Scene& scene,
                            const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress, const std::string& kind);

// The same through a rank's piece of nested levels (RenderLevels.h), with
// one rank's warnings.
RenderOutputs renderThrough(const DistributedMedium<LevelMedium>& medium, const Scene& scene,
                            const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress);

// The lattice a scattered input is reconstructed on: points spanning
// `bounds` (metres), `spacing` apart or a little less (so that they end on
// the bounds' faces), at least 4 along every axis.
UniformGrid reconstructionLattice(const Box& bounds, double spacing);

// Whether renderScene builds a uniform grid's medium slab by slab: the
// spline derivative without upsampling, from a source that offers slabs.
bool buildsBySlabs(const Scene& scene, const SampleGrid& grid, const SceneInput& index);

// Bytes that building the medium of `samples` (the grid's, or the piece's a
// rank holds) holds at its peak, the render's buffers aside: the arrays read
// as doubles and n unless built by slabs, and the medium's build.
double estimatedMediumBytes(const Scene& scene, const SampleGrid& grid, const SceneInput& index,
                            double samples);

// A uniform grid's spline medium from all its samples of n (freed as it is
// built); `asSlabs`: built as the slab route builds it, so that a rank's
// piece and the whole volume round alike.
std::unique_ptr<SplineMedium<float>> splineFromSamples(const Scene& scene, const UniformGrid& grid,
                                                       std::vector<double> n, double ambient,
                                                       bool asSlabs);

} // namespace schlieren
