#pragma once
// Records of doubles between the ranks of a distributed render, for code
// that sees the ranks' exchange only as a pointer (the imager's templates).
#include <vector>

namespace schlieren {

class PieceExchange;

int rankIn(PieceExchange& ex);
// Every rank's `mine` (one length on all ranks), in rank order.
std::vector<double> gatherFromRanks(PieceExchange& ex, const std::vector<double>& mine);
// Collective: parts[r] to rank r; returns what every rank sent this one, in
// rank order (one scatter per sending rank, as the trace's hand-overs go).
std::vector<double> sendToRanks(PieceExchange& ex, const std::vector<std::vector<double>>& parts);

} // namespace schlieren
