#pragma once
// A PieceExchange between threads of one process, one thread a rank: the
// tests' stand-in for MPI, so that a distributed trace runs in the core's
// tests. Every collective deposits each rank's vector, waits for all, reads
// what it needs and waits again, so that the next call starts clean.
#include "schlieren/rays/PieceTrace.h"

#include <algorithm>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace schlieren::testing {

class ThreadBoard {
public:
  explicit ThreadBoard(int ranks) : ranks_(ranks), slots_(std::size_t(ranks)) {}
  int ranks() const { return ranks_; }
  // Every rank's `mine`, in rank order (collective).
  std::vector<std::vector<double>> share(int rank, std::vector<double> mine) {
    slots_[std::size_t(rank)] = std::move(mine);
    wait();
    std::vector<std::vector<double>> all = slots_;
    wait();
    return all;
  }

private:
  void wait() {
    std::unique_lock<std::mutex> lock(m_);
    const long gen = generation_;
    if (++arrived_ == ranks_) {
      arrived_ = 0;
      ++generation_;
      cv_.notify_all();
      return;
    }
    cv_.wait(lock, [&] { return generation_ != gen; });
  }
  int ranks_;
  std::vector<std::vector<double>> slots_;
  std::mutex m_;
  std::condition_variable cv_;
  int arrived_ = 0;
  long generation_ = 0;
};

class ThreadExchange final : public PieceExchange {
public:
  ThreadExchange(ThreadBoard& board, int rank) : board_(board), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return board_.ranks(); }
  std::vector<double> allGather(const std::vector<double>& mine) override {
    std::vector<double> out;
    for (const std::vector<double>& v : board_.share(rank_, mine))
      out.insert(out.end(), v.begin(), v.end());
    return out;
  }
  std::vector<double> allMax(const std::vector<double>& mine) override {
    std::vector<double> out = mine;
    for (const std::vector<double>& v : board_.share(rank_, mine))
      for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = std::max(out[i], v[i]);
    return out;
  }
  std::vector<double> scatter(int root, const std::vector<std::vector<double>>& parts,
                              std::size_t length) override {
    // The root deposits its parts end to end, each after its length.
    std::vector<double> flat;
    if (rank_ == root)
      for (const std::vector<double>& p : parts) {
        flat.push_back(double(p.size()));
        flat.insert(flat.end(), p.begin(), p.end());
      }
    const std::vector<double> from = board_.share(rank_, flat)[std::size_t(root)];
    std::size_t at = 0;
    for (int r = 0; r < rank_; ++r)
      at += 1 + std::size_t(from[at]);
    std::vector<double> out(from.begin() + std::ptrdiff_t(at + 1),
                            from.begin() + std::ptrdiff_t(at + 1 + std::size_t(from[at])));
    out.resize(length);
    return out;
  }
  std::vector<double> allGatherV(const std::vector<double>& mine,
                                 const std::vector<std::size_t>&) override {
    return allGather(mine);
  }
  std::vector<double> allSum(const std::vector<double>& mine) override {
    std::vector<double> out(mine.size(), 0.0);
    for (const std::vector<double>& v : board_.share(rank_, mine)) // in rank order, as MPI may not
      for (std::size_t i = 0; i < out.size(); ++i)
        out[i] += v[i];
    return out;
  }

private:
  ThreadBoard& board_;
  int rank_;
};

// Runs body(exchange) on `ranks` threads, one a rank.
inline void onRanks(int ranks, const std::function<void(PieceExchange&)>& body) {
  ThreadBoard board(ranks);
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
    threads.emplace_back([&board, &body, r] {
      ThreadExchange ex(board, r);
      body(ex);
    });
  for (std::thread& t : threads)
    t.join();
}

} // namespace schlieren::testing
