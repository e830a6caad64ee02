#include "SchlierenLevelsOnRanks.h"

#include "SchlierenDistributed.h"
#include "SchlierenLevelInput.h"
#include "SchlierenOutputs.h"
#include "SchlierenRender.h"
#include "SchlierenRenderPieces.h"

#include "vtkAMRBox.h"
#include "vtkAlgorithm.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkOverlappingAMR.h"

#include "schlieren/rays/LevelPieces.h"
#include "schlieren/render/Render.h"
#include "schlieren/render/RenderLevels.h"

#include <algorithm>
#include <exception>
#include <memory>
#include <string>
#include <vector>

namespace schlierenvtk {

namespace {

// The blocks by level, then block: each one's level and index.
struct Block {
  unsigned Level, Index;
};

std::vector<Block> BlocksOf(vtkOverlappingAMR* amr) {
  std::vector<Block> blocks;
  for (unsigned l = 0; l < amr->GetNumberOfLevels(); ++l)
    for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k)
      blocks.push_back({l, k});
  return blocks;
}

// Whether `box` (level l's cells, the hierarchy's) meets `region` (level-0 cells).
bool Meets(const schlieren::LevelBox& box, const schlieren::PieceExtent& region, long per) {
  for (std::size_t a = 0; a < 3; ++a)
    if (std::min(long(box.lo[a]) + box.cells[a], region.hi[a] * per) <=
        std::max(long(box.lo[a]), region.lo[a] * per))
      return false;
  return true;
}

// Rank by rank: each rank's blocks to the ranks whose region they meet
// (through the controller), so that every rank ends with the values of the
// blocks its region meets and no others. n: this rank's own blocks'.
void SendToRegions(ControllerExchange& exchange, const std::vector<int>& owner,
                   const std::vector<std::vector<bool>>& meets, vtkOverlappingAMR* amr,
                   const std::vector<Block>& blocks, std::vector<std::vector<double>>& n,
                   double& valuesSent) {
  const int me = exchange.rank();
  const std::size_t ranks = std::size_t(exchange.size());
  valuesSent = 0;
  for (int root = 0; root < int(ranks); ++root) {
    std::vector<std::size_t> lengths(ranks, 0);
    std::vector<double> send;
    for (std::size_t r = 0; r < ranks; ++r)
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        if (owner[b] != root || !meets[b][r]) continue;
        lengths[r] += BlockCells(amr, blocks[b].Level, blocks[b].Index);
        if (root == me) send.insert(send.end(), n[b].begin(), n[b].end());
      }
    if (root == me) valuesSent = double(send.size());
    const std::vector<double> got =
        exchange.scatterV(root, std::move(send), lengths, lengths[std::size_t(me)]);
    std::size_t at = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (owner[b] != root || !meets[b][std::size_t(me)]) continue;
      const std::size_t count = BlockCells(amr, blocks[b].Level, blocks[b].Index);
      n[b].assign(got.begin() + std::ptrdiff_t(at), got.begin() + std::ptrdiff_t(at + count));
      at += count;
    }
  }
  for (std::size_t b = 0; b < blocks.size(); ++b)
    if (!meets[b][std::size_t(me)]) n[b] = {}; // another rank's region
}

// Every rank's samples per level (levels values each, in rank order) and
// the whole's, as field data.
void AddPieceSamples(const std::vector<double>& perRank, const schlieren::LevelHierarchy& shape,
                     const std::vector<double>& sent, vtkImageData* film) {
  const std::size_t levels = shape.levels.size();
  vtkNew<vtkDoubleArray> pieces, whole, counts;
  pieces->SetName("AMRPieceSamples");
  pieces->SetNumberOfComponents(int(levels));
  whole->SetName("AMRLevelSamples");
  whole->SetNumberOfComponents(int(levels));
  for (std::size_t at = 0; at + levels <= perRank.size(); at += levels)
    pieces->InsertNextTuple(perRank.data() + at);
  std::vector<double> all;
  for (const auto& lv : shape.levels) {
    double s = 0;
    for (const schlieren::LevelBox& b : lv)
      s += double(b.cells[0]) * double(b.cells[1]) * double(b.cells[2]);
    all.push_back(s);
  }
  whole->InsertNextTuple(all.data());
  counts->SetName("AMRSent");
  counts->SetNumberOfComponents(2);
  counts->SetComponentName(0, "BlocksSent");
  counts->SetComponentName(1, "ValuesSent");
  for (std::size_t r = 0; r + 1 < sent.size(); r += 2)
    counts->InsertNextTuple2(sent[r], sent[r + 1]);
  film->GetFieldData()->AddArray(pieces);
  film->GetFieldData()->AddArray(whole);
  film->GetFieldData()->AddArray(counts);
}

} // namespace

LevelTrace TraceLevelPieces(vtkAlgorithm* self, const schlieren::Scene& scene,
                            ControllerExchange& exchange, const schlieren::LevelHierarchy& shape,
                            const std::vector<schlieren::PieceExtent>& owned,
                            const schlieren::LevelHierarchy& piece, const double centre[3],
                            bool sourceMap) {
  std::string problem;
  const schlieren::PieceExtent& own = owned[std::size_t(exchange.rank())];
  schlieren::ResolvedScene plan;
  std::unique_ptr<schlieren::LevelMedium> medium;
  try {
    plan = schlieren::planLevels(scene, piece, {centre[0], centre[1], centre[2]});
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  const double ambient = schlieren::wholeLevelAmbient(exchange, piece);
  try {
    medium = std::make_unique<schlieren::LevelMedium>(piece, ambient);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  const int axis = plan.config.axis;
  schlieren::DeflectionColumns columns;
  const std::array<double, 3> bound = schlieren::wholeLevelBounds(exchange, *medium, axis, columns);
  schlieren::PieceExtent whole;
  whole.hi = shape.cells0;
  const schlieren::Box global = schlieren::levelOwnedBoxes(shape, {whole})[0];
  const schlieren::Vec3& h0 = shape.spacing0;
  schlieren::DistributedMedium<schlieren::LevelMedium> distributed(
      *medium, exchange, global, schlieren::levelOwnedBoxes(shape, owned), ambient, bound,
      2.0 * std::min({h0.x, h0.y, h0.z}), [self] { return self->GetAbortExecute() != 0; });
  distributed.setColumns(columns);
  ProgressAdapter progress(self, false);
  LevelTrace traced;
  traced.Out =
      schlieren::renderThrough(distributed, scene, plan, OptionsFor(self, sourceMap), &progress);
  double cells = 1;
  for (int a = 0; a < 3; ++a)
    cells *= double(own.hi[a] - own.lo[a]);
  const double samples = piece.samples();
  traced.Stats = GatherPieceStats(exchange, distributed.stats(), cells, samples, samples,
                                  schlieren::estimatedLevelBuildBytes(piece));
  return traced;
}

bool RenderLevelsOnRanks(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataObject* input,
                         const ScatteredInput::ArraySelection& select, vtkImageData* film,
                         vtkImageData* map) {
  ControllerExchange exchange(vtkMultiProcessController::GetGlobalController());
  const std::size_t ranks = std::size_t(exchange.size());
  const int me = exchange.rank();
  auto* amr = vtkOverlappingAMR::SafeDownCast(input);
  std::size_t count = 0;
  for (unsigned l = 0; amr && l < amr->GetNumberOfLevels(); ++l)
    count += amr->GetNumberOfDataSets(l);
  // The same boxes everywhere, or the composite route (which names what).
  const std::vector<double> shapes = exchange.allGather({amr ? double(count) : -1.0});
  for (double s : shapes)
    if (s != shapes[0] || s <= 0) return false;
  const std::vector<Block> blocks = BlocksOf(amr);
  // Per rank: which blocks it holds, then 0 (it takes the route), 1 (it
  // refuses) or 2 (it refuses, with a warning).
  bool tell = false;
  const std::string why = LevelsRouteRefusal(input, scene, select, tell, true);
  std::vector<double> mine;
  for (const Block& b : blocks)
    mine.push_back(amr->GetDataSet(b.Level, b.Index) ? 1 : 0);
  mine.push_back(why.empty() ? 0 : tell ? 2 : 1);
  const std::vector<double> all = exchange.allGather(mine);
  const std::size_t row = blocks.size() + 1;
  std::size_t refusing = ranks;
  for (std::size_t r = ranks; r-- > 0;)
    refusing = all[r * row + blocks.size()] > 0 ? r : refusing;
  if (refusing < ranks) {
    if (refusing == std::size_t(me) && tell) {
      vtkWarningWithObjectMacro(self, "The AMR goes through the composite route (one lattice "
                                      "at the finest spacing, which draws a line on the level "
                                      "boundaries): "
                                          << why << ".");
    }
    return false;
  }
  // Each block from the lowest rank holding it.
  std::vector<int> owner(blocks.size(), -1);
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (std::size_t r = ranks; r-- > 0;)
      owner[b] = all[r * row + b] > 0 ? int(r) : owner[b];
  for (int o : owner)
    if (o < 0) return false; // a block no rank holds: the composite route names it
  // The settings first, as one rank checks them before the input.
  std::string problem;
  try {
    schlieren::checkSettings(scene);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  // The pieces: level 0's cells split as the uniform route's samples, each
  // grown by levelGhostCells; the boxes (no values) are on every rank.
  const InputGrid g = LevelsGrid(amr);
  const schlieren::LevelHierarchy shape =
      LevelsOf(amr, std::vector<std::vector<double>>(blocks.size()), scene.lengthScale, g.centre);
  const std::vector<schlieren::PieceExtent> owned = schlieren::levelPieces(shape, int(ranks));
  for (const schlieren::PieceExtent& e : owned)
    if (e.empty())
      problem = "level 0's " + std::to_string(shape.cells0[0]) + " x " +
                std::to_string(shape.cells0[1]) + " x " + std::to_string(shape.cells0[2]) +
                " cells are too few to give each of the " + std::to_string(ranks) +
                " ranks a piece of them: render this AMR on fewer ranks";
  Agree(exchange, problem);
  std::vector<std::vector<bool>> meets(blocks.size(), std::vector<bool>(ranks, false));
  for (std::size_t r = 0; r < ranks; ++r) {
    const schlieren::PieceExtent region = schlieren::levelRegion(shape, owned[r]);
    long per = 1;
    std::size_t b = 0;
    for (std::size_t l = 0; l < shape.levels.size(); ++l, per *= shape.ratio)
      for (const schlieren::LevelBox& box : shape.levels[l])
        meets[b++][r] = Meets(box, region, per);
  }
  std::vector<std::vector<double>> n(blocks.size());
  double sentBlocks = 0, sentValues = 0;
  std::string warning;
  try {
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (owner[b] != me) continue;
      n[b] = BlockIndex(amr, blocks[b].Level, blocks[b].Index, select, scene.medium, warning);
      ++sentBlocks;
    }
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  if (!warning.empty()) vtkWarningWithObjectMacro(self, << warning);
  SendToRegions(exchange, owner, meets, amr, blocks, n, sentValues);
  const std::vector<double> sent = exchange.allGather({sentBlocks, sentValues});
  const schlieren::PieceExtent& own = owned[std::size_t(me)];
  schlieren::LevelHierarchy piece;
  try {
    const schlieren::LevelHierarchy held = LevelsOf(amr, std::move(n), scene.lengthScale, g.centre);
    piece = schlieren::cutLevels(held, schlieren::levelRegion(held, own), own);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  // Every rank traces the map's rays if any rank's map is wanted.
  const bool sourceMap = exchange.allMax({map ? 1.0 : 0.0})[0] > 0;
  const LevelTrace traced =
      TraceLevelPieces(self, scene, exchange, shape, owned, piece, g.centre, sourceMap);
  const schlieren::RenderOutputs& out = traced.Out;
  const std::vector<double>& stats = traced.Stats;
  std::vector<double> levelSamples;
  for (const auto& lv : piece.levels) {
    double s = 0;
    for (const schlieren::LevelBox& b : lv)
      s += double(b.cells[0]) * double(b.cells[1]) * double(b.cells[2]);
    levelSamples.push_back(s);
  }
  const std::vector<double> perRank = exchange.allGather(levelSamples);
  if (out.cancelled || me != 0) return true;
  WriteOutputs(scene, out.image, out.layout, g, film, map);
  AddLevelsMarker(piece, film);
  AddGatheredStats(stats, film);
  AddPieceSamples(perRank, shape, sent, film);
  return true;
}

} // namespace schlierenvtk
