#include "SchlierenLevelsOnRanks.h"

#include "SchlierenDistributed.h"
#include "SchlierenLevelInput.h"

#include "vtkAlgorithm.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkOverlappingAMR.h"

#include "schlieren/render/Render.h"

#include <exception>
#include <string>
#include <vector>

namespace schlierenvtk {

bool RenderLevelsOnRanks(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataObject* input,
                         const ScatteredInput::ArraySelection& select, vtkImageData* film,
                         vtkImageData* map) {
  ControllerExchange exchange(vtkMultiProcessController::GetGlobalController());
  const std::size_t ranks = std::size_t(exchange.size());
  auto* amr = vtkOverlappingAMR::SafeDownCast(input);
  std::size_t blocks = 0;
  for (unsigned l = 0; amr && l < amr->GetNumberOfLevels(); ++l)
    blocks += amr->GetNumberOfDataSets(l);
  // The same boxes everywhere, or the composite route (which names what).
  const std::vector<double> shapes = exchange.allGather({amr ? double(blocks) : -1.0});
  for (double s : shapes)
    if (s != shapes[0] || s <= 0) return false;
  // Per rank: which blocks it holds, then 0 (it takes the route), 1 (it
  // refuses) or 2 (it refuses, with a warning).
  bool tell = false;
  const std::string why = LevelsRouteRefusal(input, scene, select, tell, true);
  std::vector<double> mine;
  for (unsigned l = 0; l < amr->GetNumberOfLevels(); ++l)
    for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k)
      mine.push_back(amr->GetDataSet(l, k) ? 1 : 0);
  mine.push_back(why.empty() ? 0 : tell ? 2 : 1);
  const std::vector<double> all = exchange.allGather(mine);
  const std::size_t row = blocks + 1;
  std::size_t refusing = ranks;
  for (std::size_t r = ranks; r-- > 0;)
    refusing = all[r * row + blocks] > 0 ? r : refusing;
  if (refusing < ranks) {
    if (refusing == std::size_t(exchange.rank()) && tell) {
      vtkWarningWithObjectMacro(self, "The AMR goes through the composite route (one lattice "
                                      "at the finest spacing, which draws a line on the level "
                                      "boundaries): "
                                          << why << ".");
    }
    return false;
  }
  // Each block from the lowest rank holding it.
  std::vector<int> owner(blocks, -1);
  for (std::size_t b = 0; b < blocks; ++b)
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
  std::vector<double> values;
  double sentBlocks = 0;
  std::string warning;
  try {
    std::size_t b = 0;
    for (unsigned l = 0; l < amr->GetNumberOfLevels(); ++l)
      for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k, ++b) {
        if (owner[b] != exchange.rank()) continue;
        const std::vector<double> n = BlockIndex(amr, l, k, select, scene.medium, warning);
        values.insert(values.end(), n.begin(), n.end());
        ++sentBlocks;
      }
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  if (!warning.empty()) vtkWarningWithObjectMacro(self, << warning);
  const std::vector<double> sent = exchange.allGather({sentBlocks, double(values.size())});
  const std::vector<double> gathered = exchange.gatherV(0, values);
  if (exchange.rank() != 0) return true;
  // Rank by rank, each rank's blocks in order (gatherV's order).
  std::vector<std::vector<double>> n(blocks);
  std::size_t at = 0;
  for (int r = 0; r < int(ranks); ++r) {
    std::size_t b = 0;
    for (unsigned l = 0; l < amr->GetNumberOfLevels(); ++l)
      for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k, ++b) {
        if (owner[b] != r) continue;
        const std::size_t count = BlockCells(amr, l, k);
        n[b].assign(gathered.begin() + long(at), gathered.begin() + long(at + count));
        at += count;
      }
  }
  if (!RenderLevels(self, scene, amr, std::move(n), film, map)) return true;
  vtkNew<vtkDoubleArray> counts;
  counts->SetName("AMRGather");
  counts->SetNumberOfComponents(2);
  counts->SetComponentName(0, "BlocksSent");
  counts->SetComponentName(1, "ValuesSent");
  for (std::size_t r = 0; r + 1 < sent.size(); r += 2)
    counts->InsertNextTuple2(sent[r], sent[r + 1]);
  film->GetFieldData()->AddArray(counts);
  return true;
}

} // namespace schlierenvtk
