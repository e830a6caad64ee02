#include "SchlierenRenderPieces.h"

#include "SchlierenLevelsOnRanks.h"
#include "SchlierenMaskedPieces.h"
#include "SchlierenOutputs.h"
#include "SchlierenRender.h"
#include "SchlierenScatteredPieces.h"
#include "SchlierenSceneInput.h"
#include "SchlierenWholeGrid.h"

#include "vtkAlgorithm.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"

#include "schlieren/medium/BodyMedium.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/rays/PieceTrace.h"
#include "schlieren/scene/Scene.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

namespace schlierenvtk {

namespace {

using schlieren::InvalidInput;

// What a rank holds of a render over several ranks, before the medium.
struct PieceSetup {
  schlierenvtk::InputGrid Whole;     // the whole volume's grid, no samples
  schlieren::ResolvedScene Resolved; // the whole volume's plan
  bool BySlabs = false;              // built as one rank builds it (see BuildPieceMedium)
  schlierenvtk::InputGrid Grid;      // this rank's piece and its ghosts
  schlierenvtk::PieceSamples Samples;
  // n over the piece and its ghosts: slab by slab from its arrays where one
  // rank builds by slabs, else read whole.
  std::optional<ArrayInput> Slabs;
  std::vector<double> N;
  schlierenvtk::BoundarySum Boundary; // this rank's part of the ambient index
  // n fitted on a scattered input's lattice: its spline as the core builds
  // it (the spline derivative, whatever the Gradient asked for).
  bool Reconstructed = false;
  double HeldWhole = 0;  // values of n held whole at the build's peak
  double BuildBytes = 0; // the memory check's figure for the build
  // Solid bodies in a scattered input's lattice: the piece's marks (as N's
  // nodes; empty on a rank that owns no piece).
  bool Bodies = false;
  std::vector<std::uint8_t> Solid;
  // Masked samples (a valid-sample mask): N in the input's order, filled over
  // the whole volume before the build.
  schlierenvtk::MaskedPiece Mask;
};

// This rank's plan and index (local work: errors are agreed on afterwards).
// pieces: in the traced order (Mirrored along `reversed`). masked: some
// rank's piece has a valid-sample mask (one rank then builds from n whole).
void SetUpPiece(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataSet* wholeSet,
                vtkDataSet* input, const schlierenvtk::IndexArrays& arrays, bool cells, bool masked,
                const schlierenvtk::Pieces& pieces, const std::array<bool, 3>& reversed,
                PieceSetup& setup) {
  int asked[6], got[6];
  schlierenvtk::RequestedExtent(pieces, asked);
  const bool mine = !pieces.Owned[static_cast<std::size_t>(pieces.Rank)].empty();
  schlierenvtk::ExtentOf(input, got);
  int inInputOrder[6];
  std::copy(got, got + 6, inInputOrder);
  schlierenvtk::MirrorExtent(pieces.Whole, reversed, got);
  if (mine && !schlierenvtk::CoversExtent(asked, got)) {
    // As the input's extents, not the traced order's.
    schlierenvtk::MirrorExtent(pieces.Whole, reversed, got);
    schlierenvtk::MirrorExtent(pieces.Whole, reversed, asked);
    schlierenvtk::ThrowExtentShortfall(
        pieces, asked, got,
        "the piece and " + std::to_string(schlierenvtk::kGhostLevels) + " ghost layers",
        " (ParaView's Resample To Image on several ranks does); give the unstructured data to "
        "this filter directly, which reconstructs it as one scene, or save the resampled image "
        "and read it back");
  }
  setup.Samples = schlierenvtk::SamplesOf(pieces, mine ? got : asked, cells);
  const std::array<int, 3>& d = setup.Samples.Dims;
  schlieren::validateScene(scene);
  ArrayInput whole(wholeSet, arrays, cells, scene.medium);
  const schlieren::SampleGrid wholeGrid = whole.describe(scene.lengthScale);
  setup.Whole = whole.Grid;
  setup.Resolved =
      schlieren::planScene(scene, wholeGrid, whole, double(d[0]) * double(d[1]) * double(d[2]));
  setup.BySlabs = schlieren::buildsBySlabs(scene, wholeGrid, whole) && !masked;
  if (!mine) {
    return;
  }
  setup.BuildBytes =
      schlieren::estimatedMediumBytes(scene, wholeGrid, whole, setup.Samples.samples());
  setup.Grid = setup.Whole;
  setup.Grid.dims = d;
  setup.Grid.grid.dims = d;
  const schlieren::UniformGrid& g = setup.Whole.grid;
  const std::array<int, 3>& o = setup.Samples.Offset;
  setup.Grid.grid.origin = {g.origin.x + o[0] * g.spacing.x, g.origin.y + o[1] * g.spacing.y,
                            g.origin.z + o[2] * g.spacing.z};
  const std::size_t slab = std::size_t(d[0]) * std::size_t(d[1]);
  if (setup.BySlabs) {
    // Every slab read once here, for the checks (bad data stops every rank
    // before any builds) and the boundary's part; the build reads them again.
    setup.Slabs.emplace(nullptr, arrays, cells, scene.medium);
    setup.Slabs->Grid = setup.Grid;
    std::vector<double> n(slab);
    for (int k = 0; k < d[2]; ++k) {
      setup.Slabs->slab(k, n.data(), false);
      setup.Boundary.AddSlab(n.data(), k, setup.Samples);
    }
    return;
  }
  std::string warning;
  if (masked) {
    // Its masked samples are filled over the whole volume (FillMaskedPiece).
    setup.N = schlierenvtk::ReadMaskedPiece(
        arrays, scene.medium,
        schlierenvtk::SamplesOf(schlierenvtk::Mirrored(pieces, reversed), inInputOrder, cells),
        setup.Mask, warning);
    if (!warning.empty()) {
      vtkWarningWithObjectMacro(self, << warning);
    }
    setup.HeldWhole = double(setup.N.size());
    return;
  }
  ArrayInput piece(nullptr, arrays, cells, scene.medium);
  piece.Grid = setup.Grid;
  setup.N = piece.all(warning);
  if (!warning.empty()) {
    vtkWarningWithObjectMacro(self, << warning);
  }
  setup.HeldWhole = double(setup.N.size());
  setup.Boundary.AddPiece(setup.N.data(), setup.Samples);
}

// The medium over this rank's piece (an ambient stand-in for an empty one),
// built as one rank builds it (by slabs from the arrays where it would), so
// that the coefficients are the same.
std::unique_ptr<schlieren::SplineMedium<float>>
BuildPieceMedium(const schlieren::Scene& scene, PieceSetup& setup, double ambient) {
  std::unique_ptr<schlieren::SplineMedium<float>> medium;
  if (setup.Slabs) {
    ArrayInput& source = *setup.Slabs;
    medium = std::make_unique<schlieren::SplineMedium<float>>(
        setup.Grid.grid, [&source](int k, double* out, bool rim) { source.slab(k, out, rim); },
        ambient);
    setup.Slabs.reset();
  } else if (!setup.N.empty() && setup.Reconstructed) {
    medium = std::make_unique<schlieren::SplineMedium<float>>(setup.Grid.grid, setup.N.data(),
                                                              setup.N.size(), ambient);
    setup.N = {};
  } else if (!setup.N.empty()) {
    medium =
        schlieren::splineFromSamples(scene, setup.Grid.grid, std::move(setup.N), ambient, false);
  } else {
    schlieren::UniformGrid none;
    const std::vector<double> n(none.sampleCount(), ambient);
    return std::make_unique<schlieren::SplineMedium<float>>(none, n.data(), n.size(), ambient);
  }
  // Lookups in the whole volume's index frame: with the whole's coefficients
  // (the prefilter's direct form), the same floats as on one rank.
  medium->placeInWhole(setup.Whole.grid, setup.Samples.Offset);
  return medium;
}

std::vector<double> PieceStats(schlieren::PieceExchange& exchange,
                               const schlieren::PieceTraceStats& st, const PieceSetup& setup,
                               const schlierenvtk::Pieces& pieces) {
  const schlieren::PieceExtent& own = pieces.Owned[static_cast<std::size_t>(pieces.Rank)];
  double cells = 1;
  for (int a = 0; a < 3; ++a) {
    cells *= own.empty() ? 0.0 : double(own.hi[a] - own.lo[a]);
  }
  const double samples = cells > 0 ? setup.Samples.samples() : 0.0;
  return GatherPieceStats(exchange, st, cells, samples, setup.HeldWhole, setup.BuildBytes);
}

// What the trace over the pieces gives: the film (rank 0) and every rank's
// PieceStats.
struct PieceRender {
  schlieren::RenderOutputs Out;
  std::vector<double> Stats;
};

// Collective: the trace of this rank's piece `m` (`spline`: its spline)
// shared with the others, every rank's stats.
template <class M>
PieceRender TraceThrough(vtkAlgorithm* self, const schlieren::Scene& scene, PieceSetup& setup,
                         const schlierenvtk::Pieces& pieces,
                         schlierenvtk::ControllerExchange& exchange, double ambient, bool sourceMap,
                         const M& m, const schlieren::SplineMedium<float>& spline) {
  const schlieren::UniformGrid& g = setup.Whole.grid;
  const int axis = setup.Resolved.config.axis;
  std::array<double, 3> bound{INFINITY, INFINITY, INFINITY};
  bound[static_cast<std::size_t>(axis)] = schlierenvtk::WholeDeflectionBound(
      exchange, setup.Samples.OwnedHi[0] > setup.Samples.OwnedLo[0] ? &spline : nullptr,
      setup.Samples, axis, ambient, g.spacing[axis]);
  const schlieren::Box box = g.bounds();
  schlieren::DistributedMedium<M> medium(m, exchange, box, schlierenvtk::OwnedBoxes(pieces, g, box),
                                         ambient, bound,
                                         2.0 * std::min({g.spacing.x, g.spacing.y, g.spacing.z}),
                                         [self] { return self->GetAbortExecute() != 0; });
  // A window launches light by the columns' bounds, as on one rank.
  const schlieren::ShadowgraphConfig& config = setup.Resolved.config;
  if (schlieren::windowIsSet(config.window) && std::isnan(config.maxDisplacement)) {
    medium.setColumns(
        schlierenvtk::WholeDeflectionColumns(exchange, spline, setup.Samples, g, axis, ambient));
  }
  ProgressAdapter progress(self, false);
  PieceRender render;
  render.Out = schlieren::renderThrough(medium, scene, setup.Resolved, OptionsFor(self, sourceMap),
                                        &progress);
  render.Stats = PieceStats(exchange, medium.stats(), setup, pieces);
  return render;
}

// Collective: this rank's piece's medium (with its solid bodies where the
// lattice holds any), the trace shared with the others, every rank's stats.
// `problem`: this rank's error so far.
PieceRender TracePiece(vtkAlgorithm* self, const schlieren::Scene& scene, PieceSetup& setup,
                       const schlierenvtk::Pieces& pieces,
                       schlierenvtk::ControllerExchange& exchange, double ambient, bool sourceMap,
                       std::string problem) {
  std::unique_ptr<schlieren::SplineMedium<float>> piece;
  std::unique_ptr<schlieren::BodyMedium> bodies;
  try {
    piece = BuildPieceMedium(scene, setup, ambient);
    if (setup.Bodies) {
      schlieren::SolidMask mask;
      if (!setup.Solid.empty()) {
        mask = schlieren::SolidMask(setup.Grid.grid, std::move(setup.Solid));
        mask.placeInWhole(setup.Whole.grid, setup.Samples.Offset);
      }
      setup.Solid = {};
      bodies = std::make_unique<schlieren::BodyMedium>(std::move(piece), std::move(mask));
    }
  } catch (const std::exception& e) {
    problem = e.what();
  }
  schlierenvtk::Agree(exchange, problem);
  if (bodies) {
    return TraceThrough(self, scene, setup, pieces, exchange, ambient, sourceMap, *bodies,
                        bodies->spline());
  }
  return TraceThrough(self, scene, setup, pieces, exchange, ambient, sourceMap, *piece, *piece);
}

// The film's PieceTrace and PieceMemory from every rank's PieceStats.
void AddStats(const std::vector<double>& stats, vtkImageData* film) {
  AddGatheredStats(stats, film);
}

// What every rank needs of rank 0's reconstructed lattice: whether one
// follows, the grid the core planned it on (SampleGrid), the ambient index
// and whether the map is wanted.
constexpr std::size_t kLatticeWords = 23;

std::vector<double> LatticeWords(const schlieren::ScatteredLattice* lattice, bool sourceMap) {
  std::vector<double> w(kLatticeWords, 0.0);
  if (!lattice) {
    return w;
  }
  const schlieren::SampleGrid& g = lattice->grid;
  std::size_t at = 0;
  w[at++] = 1;
  for (int a = 0; a < 3; ++a) {
    w[at++] = g.grid.origin[a];
    w[at++] = g.grid.spacing[a];
    w[at++] = g.grid.dims[std::size_t(a)];
    w[at++] = g.bounds.lo[a];
    w[at++] = g.bounds.hi[a];
    w[at++] = g.centre[std::size_t(a)];
  }
  w[at++] = g.cellSize;
  w[at++] = g.scatteredSamples;
  w[at++] = lattice->ambient;
  w[at++] = sourceMap ? 1 : 0;
  return w;
}

// The SampleGrid of LatticeWords, as the core described it on rank 0.
schlieren::SampleGrid LatticeGrid(const std::vector<double>& w, const std::string& kind) {
  schlieren::SampleGrid g;
  std::size_t at = 1;
  double origin[3], spacing[3], lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    origin[a] = w[at++];
    spacing[a] = w[at++];
    g.grid.dims[std::size_t(a)] = int(w[at++]);
    lo[a] = w[at++];
    hi[a] = w[at++];
    g.centre[std::size_t(a)] = w[at++];
  }
  g.grid.origin = {origin[0], origin[1], origin[2]};
  g.grid.spacing = {spacing[0], spacing[1], spacing[2]};
  g.grid.centering = schlieren::Centering::Point;
  g.bounds = {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
  g.dims = g.grid.dims;
  g.uniform = true;
  g.scattered = true;
  g.cellSize = w[at++];
  g.scatteredSamples = w[at++];
  g.kind = kind;
  return g;
}

// The lattice of `grid` cut as a uniform volume is (PlanPieces): its nodes
// as the points of the whole extent.
schlierenvtk::Pieces LatticePieces(schlieren::PieceExchange& exchange,
                                   const schlieren::UniformGrid& grid) {
  schlierenvtk::Pieces p;
  p.Controller = vtkMultiProcessController::GetGlobalController();
  p.Rank = exchange.rank();
  p.Ranks = exchange.size();
  std::array<int, 3> cells{};
  for (int a = 0; a < 3; ++a) {
    p.Whole[2 * a] = 0;
    p.Whole[2 * a + 1] = grid.dims[std::size_t(a)] - 1;
    cells[std::size_t(a)] = grid.dims[std::size_t(a)] - 1;
  }
  p.Owned = schlieren::splitPieces(cells, p.Ranks, schlierenvtk::kPieceAlign);
  return p;
}

// Rank r's piece and ghosts as its samples (none for a rank that owns no cells).
schlierenvtk::PieceSamples LatticePiece(schlierenvtk::Pieces pieces, int rank, bool& owns) {
  pieces.Rank = rank;
  owns = !pieces.Owned[static_cast<std::size_t>(rank)].empty();
  int extent[6];
  schlierenvtk::RequestedExtent(pieces, extent);
  return schlierenvtk::SamplesOf(pieces, extent, false);
}

// Rank 0: every rank's piece of `values` (the whole lattice, freed), in rank order.
std::vector<double> LatticeParts(const schlierenvtk::Pieces& pieces, const std::array<int, 3>& dims,
                                 std::vector<double> values, std::vector<std::size_t>& lengths) {
  std::vector<double> send;
  lengths.assign(static_cast<std::size_t>(pieces.Ranks), 0);
  for (int r = 0; r < pieces.Ranks; ++r) {
    bool owns = false;
    const schlierenvtk::PieceSamples s = LatticePiece(pieces, r, owns);
    if (!owns) {
      continue;
    }
    const std::size_t before = send.size();
    for (int k = 0; k < s.Dims[2]; ++k) {
      for (int j = 0; j < s.Dims[1]; ++j) {
        const std::size_t row =
            (std::size_t(k + s.Offset[2]) * std::size_t(dims[1]) + std::size_t(j + s.Offset[1])) *
                std::size_t(dims[0]) +
            std::size_t(s.Offset[0]);
        send.insert(send.end(), values.begin() + std::ptrdiff_t(row),
                    values.begin() + std::ptrdiff_t(row + std::size_t(s.Dims[0])));
      }
    }
    lengths[static_cast<std::size_t>(r)] = send.size() - before;
  }
  return send;
}

// Collective: a scattered input's reconstructed lattice traced over the
// ranks as a uniform volume's pieces are: rank 0 (`lattice`: its fit; null
// elsewhere) sends each rank its piece of n with the ghosts, and each builds
// its piece's spline and traces. `bytesSent`: what rank 0 sent of n.
// `fitted`: this rank's piece as it fitted it (no lattice then).
PieceRender TraceLatticeOnRanks(vtkAlgorithm* self, const schlieren::Scene& scene,
                                schlierenvtk::ControllerExchange& exchange, ScatteredInput& source,
                                const std::vector<double>& words,
                                schlieren::ScatteredLattice* lattice, double& bytesSent,
                                std::vector<double>* fitted = nullptr,
                                schlierenvtk::ScatteredPieces* bodies = nullptr) {
  const schlieren::SampleGrid grid = LatticeGrid(words, source.Grid.kind);
  const double ambient = words[kLatticeWords - 2];
  const bool sourceMap = words[kLatticeWords - 1] > 0;
  const schlierenvtk::Pieces pieces = LatticePieces(exchange, grid.grid);
  PieceSetup setup;
  setup.Reconstructed = true;
  bool mine = false;
  setup.Samples = LatticePiece(pieces, pieces.Rank, mine);
  setup.Whole.grid = grid.grid;
  setup.Whole.dims = grid.dims;
  setup.Grid = setup.Whole;
  const std::array<int, 3>& d = setup.Samples.Dims;
  const std::array<int, 3>& o = setup.Samples.Offset;
  setup.Grid.dims = d;
  setup.Grid.grid.dims = d;
  const schlieren::UniformGrid& g = grid.grid;
  setup.Grid.grid.origin = {g.origin.x + o[0] * g.spacing.x, g.origin.y + o[1] * g.spacing.y,
                            g.origin.z + o[2] * g.spacing.z};
  const double samples = mine ? setup.Samples.samples() : 0.0;
  std::string problem;
  std::vector<double> send;
  std::vector<std::size_t> lengths;
  try {
    // Rank 0's plan is the core's; the others plan alike on the same grid,
    // with the memory of their piece.
    setup.Resolved = lattice ? lattice->plan : schlieren::planScene(scene, grid, source, samples);
    setup.BuildBytes = mine ? schlieren::estimatedMediumBytes(scene, grid, source, samples) : 0.0;
    setup.HeldWhole = lattice ? double(g.sampleCount()) : samples;
    if (lattice) {
      send = LatticeParts(pieces, g.dims, std::move(lattice->values), lengths);
      bytesSent = 8.0 * double(send.size() - lengths[0]);
    }
  } catch (const std::exception& e) {
    problem = e.what();
  }
  schlierenvtk::Agree(exchange, problem);
  setup.N = fitted ? std::move(*fitted)
                   : exchange.scatterV(0, std::move(send), lengths, std::size_t(samples));
  if (bodies && bodies->Bodies) {
    setup.Bodies = true;
    setup.Solid = std::move(bodies->Solid);
  }
  return TracePiece(self, scene, setup, pieces, exchange, ambient, sourceMap, problem);
}

// ScatteredFit: per rank the samples it held and the lattice nodes it
// fitted, the whole input's samples and nodes, and the route.
// The film's ScatteredGather: each rank's samples and bytes sent (`sent`, 2
// a rank) and the bytes of n rank 0 sent out (`latticeBytes`, 0 for none).
void AddScatteredGather(vtkImageData* film, const std::vector<double>& sent, double latticeBytes) {
  auto gathered = vtkSmartPointer<vtkDoubleArray>::New();
  gathered->SetName("ScatteredGather");
  gathered->SetNumberOfComponents(3);
  gathered->SetComponentName(0, "SamplesSent");
  gathered->SetComponentName(1, "BytesSent");
  gathered->SetComponentName(2, "LatticeBytesSent");
  for (std::size_t r = 0; r + 1 < sent.size(); r += 2) {
    gathered->InsertNextTuple3(sent[r], sent[r + 1], r == 0 ? latticeBytes : 0.0);
  }
  film->GetFieldData()->AddArray(gathered);
}

void AddScatteredFit(vtkImageData* film, const std::vector<double>& held, double samples,
                     double nodes, const std::string& route) {
  auto fit = vtkSmartPointer<vtkDoubleArray>::New();
  fit->SetName("ScatteredFit");
  fit->SetNumberOfComponents(4);
  fit->SetComponentName(0, "SamplesHeld");
  fit->SetComponentName(1, "NodesFitted");
  fit->SetComponentName(2, "WholeSamples");
  fit->SetComponentName(3, "WholeNodes");
  for (std::size_t r = 0; r + 1 < held.size(); r += 2) {
    fit->InsertNextTuple4(held[r], held[r + 1], samples, nodes);
  }
  film->GetFieldData()->AddArray(fit);
  auto why = vtkSmartPointer<vtkStringArray>::New();
  why->SetName("ScatteredFitRoute");
  why->InsertNextValue(route);
  film->GetFieldData()->AddArray(why);
}

// Collective: the lattice fitted in pieces (SchlierenScatteredPieces.h) and
// traced over the ranks; false where the input stays on the rank-0 route.
bool RenderFittedPieces(vtkAlgorithm* self, const schlieren::Scene& scene,
                        schlierenvtk::ControllerExchange& exchange, ScatteredInput& source,
                        vtkImageData* film, vtkImageData* map, std::string& route) {
  const schlieren::RenderOptions options = OptionsFor(self, map != nullptr);
  schlierenvtk::ScatteredPieces fitted =
      schlierenvtk::FitScatteredPieces(exchange, source, scene, options.warn);
  if (!fitted.Fitted) {
    route = "rank 0: " + fitted.Reason;
    return false;
  }
  const std::vector<double> sent = exchange.allGather({source.SentSamples, source.SentBytes});
  schlieren::RenderOutputs out;
  std::vector<double> stats;
  if (fitted.Levels.Fitted) {
    // A graded mesh's levels, traced in their pieces.
    const bool sourceMap = exchange.allMax({map ? 1.0 : 0.0})[0] > 0;
    schlierenvtk::LevelTrace traced = schlierenvtk::TraceLevelPieces(
        self, scene, exchange, fitted.Levels.Shape, fitted.Levels.Owned, fitted.Levels.Piece,
        source.Grid.centre, sourceMap);
    out = std::move(traced.Out);
    stats = std::move(traced.Stats);
    out.reconstructionLevels = int(fitted.Levels.Shape.levels.size());
  } else {
    schlieren::ResolvedScene unused;
    schlieren::ScatteredLattice lattice{fitted.Grid, unused, {}, fitted.Ambient};
    const std::vector<double> words =
        exchange.broadcast(0, LatticeWords(&lattice, map != nullptr), kLatticeWords);
    double latticeBytes = 0;
    PieceRender render = TraceLatticeOnRanks(self, scene, exchange, source, words, nullptr,
                                             latticeBytes, &fitted.N, &fitted);
    out = std::move(render.Out);
    stats = std::move(render.Stats);
    out.reconstructionLevels = 1;
  }
  if (exchange.rank() != 0 || out.cancelled) {
    return true;
  }
  out.reconstructionSamples = fitted.WholeNodes;
  WriteOutputs(scene, out.image, out.layout, source.Grid, film, map);
  MarkReconstruction(film, out);
  AddScatteredGather(film, sent, 0.0);
  AddScatteredFit(film, fitted.Held, fitted.WholeSamples, fitted.WholeNodes, "pieces");
  AddStats(stats, film);
  return true;
}

} // namespace

void RenderPieces(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataSet* whole,
                  vtkDataSet* input, const schlierenvtk::IndexArrays& arrays, bool cells,
                  const schlierenvtk::Pieces& given, std::string problem, vtkImageData* film,
                  vtkImageData* map) {
  schlierenvtk::ControllerExchange exchange(given.Controller);
  schlierenvtk::Agree(exchange, problem);
  // An empty piece has no arrays to say where the samples sit; every rank
  // traces the map's rays if any rank's map is wanted; a mask on any piece
  // (blanking can hide samples of some pieces only) sends every piece the
  // masked way, as one rank goes.
  const std::vector<double> agreed =
      exchange.allMax({cells ? 1.0 : 0.0, map ? 1.0 : 0.0, arrays.validMask ? 1.0 : 0.0});
  cells = agreed[0] > 0;
  PieceSetup setup;
  // Decreasing rectilinear axes are traced increasing, as on one rank: so
  // are the pieces' cells.
  const std::array<bool, 3> reversed = schlierenvtk::DecreasingAxes(whole);
  const schlierenvtk::Pieces pieces = schlierenvtk::Mirrored(given, reversed);
  try {
    SetUpPiece(self, scene, whole, input, arrays, cells, agreed[2] > 0, pieces, reversed, setup);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  schlierenvtk::Agree(exchange, problem);
  if (schlierenvtk::FillMaskedPiece(exchange, reversed, setup.Mask, setup.N)) {
    setup.Boundary.AddPiece(setup.N.data(), setup.Samples);
  }
  const double ambient = schlierenvtk::WholeBoundaryMean(exchange, setup.Boundary);
  const PieceRender render =
      TracePiece(self, scene, setup, pieces, exchange, ambient, agreed[1] > 0, problem);
  if (render.Out.cancelled || pieces.Rank != 0) {
    return;
  }
  WriteOutputs(scene, render.Out.image, render.Out.layout, setup.Whole, film, map);
  AddStats(render.Stats, film);
}

void RenderScatteredOnRanks(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataObject* input,
                            const ScatteredInput::ArraySelection& select, vtkImageData* film,
                            vtkImageData* map) {
  schlierenvtk::ControllerExchange exchange(vtkMultiProcessController::GetGlobalController());
  // The settings first, as one rank checks them before the input.
  std::string problem;
  try {
    schlieren::checkSettings(scene);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  schlierenvtk::Agree(exchange, problem);
  ScatteredInput source(input, select, scene.medium);
  std::string route;
  if (RenderFittedPieces(self, scene, exchange, source, film, map, route)) {
    return;
  }
  source.Gather(exchange, scene);
  const std::vector<double> sent = exchange.allGather({source.SentSamples, source.SentBytes});
  // Rank 0 reconstructs; then it says whether a lattice follows for the
  // ranks to trace (levels and solid bodies it traces alone: nested
  // lattices and a bodies' mask are not cut into pieces).
  double latticeBytes = 0;
  if (exchange.rank() != 0) {
    const std::vector<double> words = exchange.broadcast(0, {}, kLatticeWords);
    if (words[0] > 0) {
      TraceLatticeOnRanks(self, scene, exchange, source, words, nullptr, latticeBytes);
    }
    return;
  }
  bool told = false;
  PieceRender render;
  schlieren::RenderOptions options = OptionsFor(self, map != nullptr);
  options.traceLattice = [&](schlieren::ScatteredLattice& lattice) {
    const std::vector<double> words =
        exchange.broadcast(0, LatticeWords(&lattice, map != nullptr), kLatticeWords);
    told = true;
    render = TraceLatticeOnRanks(self, scene, exchange, source, words, &lattice, latticeBytes);
    return render.Out;
  };
  ProgressAdapter progress(self, true);
  schlieren::RenderOutputs out;
  try {
    out = schlieren::renderScene(scene, source, options, &progress);
  } catch (...) {
    if (!told) {
      exchange.broadcast(0, LatticeWords(nullptr, false), kLatticeWords);
    }
    throw;
  }
  if (!told) {
    exchange.broadcast(0, LatticeWords(nullptr, false), kLatticeWords);
  }
  if (out.cancelled) {
    return;
  }
  WriteOutputs(scene, out.image, out.layout, source.Grid, film, map);
  MarkReconstruction(film, out);
  AddScatteredGather(film, sent, latticeBytes);
  const std::size_t ranks = sent.size() / 2;
  std::vector<double> held(2 * ranks, 0.0);
  held[0] = out.reconstructionLevels == 1 ? source.SpreadGrid().scatteredSamples : 0.0;
  held[1] = out.reconstructionLevels == 1 ? out.reconstructionSamples : 0.0;
  AddScatteredFit(film, held, held[0], held[1], route);
  if (told) {
    AddStats(render.Stats, film);
  }
}

// Per rank: kPieceTrace trace counts, then kPieceMemory values of its piece.
constexpr std::size_t kPieceTrace = 8, kPieceMemory = 3;

std::vector<double> GatherPieceStats(schlieren::PieceExchange& exchange,
                                     const schlieren::PieceTraceStats& st, double cells,
                                     double samples, double heldWhole, double buildBytes) {
  return exchange.allGather({double(st.rounds), double(st.handedOff), double(st.received),
                             st.bytesSent, cells, double(st.depositedBeams),
                             double(st.gatheredRays), double(st.heldVertices), samples, heldWhole,
                             samples > 0 ? buildBytes / samples : 0.0});
}

void AddGatheredStats(const std::vector<double>& stats, vtkImageData* film) {
  std::vector<double> trace, memory;
  for (std::size_t at = 0; at < stats.size(); at += kPieceTrace + kPieceMemory) {
    trace.insert(trace.end(), stats.begin() + std::ptrdiff_t(at),
                 stats.begin() + std::ptrdiff_t(at + kPieceTrace));
    memory.insert(memory.end(), stats.begin() + std::ptrdiff_t(at + kPieceTrace),
                  stats.begin() + std::ptrdiff_t(at + kPieceTrace + kPieceMemory));
  }
  AddPieceStats(trace, memory, film);
}

void StandForWholeImage(vtkInformationVector* outputVector, vtkImageData* film, vtkImageData* map) {
  for (int port = 0; port < 2; ++port) {
    vtkInformation* info = outputVector->GetInformationObject(port);
    vtkDataObject* out = port == 0 ? static_cast<vtkDataObject*>(film) : map;
    if (out && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT())) {
      out->GetInformation()->Set(vtkDataObject::ALL_PIECES_EXTENT(),
                                 info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
    }
  }
}

} // namespace schlierenvtk
