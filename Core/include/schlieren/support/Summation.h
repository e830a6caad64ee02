#pragma once
// Neumaier's compensated sum: power budgets add up hundreds of thousands of
// near-equal beam powers, where a plain running sum drifts by ~N eps.
#include <cmath>

namespace schlieren {

struct CompensatedSum {
  double sum = 0, compensation = 0;
  void add(double x) {
    const double t = sum + x;
    compensation += std::fabs(sum) >= std::fabs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + compensation; }
};

} // namespace schlieren
