#include "schlieren/rays/RankRecords.h"

#include "schlieren/rays/PieceTrace.h"

namespace schlieren {

int rankIn(PieceExchange& ex) {
  return ex.rank();
}

std::vector<double> gatherFromRanks(PieceExchange& ex, const std::vector<double>& mine) {
  return ex.allGather(mine);
}

std::vector<double> sendToRanks(PieceExchange& ex, const std::vector<std::vector<double>>& parts) {
  const std::size_t n = std::size_t(ex.size()), me = std::size_t(ex.rank());
  std::vector<double> sizes(n, 0.0);
  for (std::size_t r = 0; r < n && r < parts.size(); ++r)
    sizes[r] = double(parts[r].size());
  const std::vector<double> all = ex.allGather(sizes); // all[root * n + r]: root's to r
  std::vector<double> received;
  for (std::size_t root = 0; root < n; ++root) {
    double sends = 0;
    for (std::size_t r = 0; r < n; ++r)
      sends += all[root * n + r];
    if (sends == 0) continue;
    const std::vector<double> got =
        ex.scatter(int(root), root == me ? parts : std::vector<std::vector<double>>{},
                   std::size_t(all[root * n + me]));
    received.insert(received.end(), got.begin(), got.end());
  }
  return received;
}

} // namespace schlieren
