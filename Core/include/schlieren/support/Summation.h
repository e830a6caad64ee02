#pragma once
// Sums that do not drift (CompensatedSum) or do not depend on the order of
// their terms at all (ExactSum).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace schlieren {

// Neumaier's compensated sum: power budgets add up hundreds of thousands of
// near-equal beam powers, where a plain running sum drifts by ~N eps.
struct CompensatedSum {
  double sum = 0, compensation = 0;
  void add(double x) {
    const double t = sum + x;
    compensation += std::fabs(sum) >= std::fabs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + compensation; }
};

// The exact sum of doubles as a fixed-point integer over the whole double
// range (32-bit digits): whatever the order of the terms, or how they were
// split between partial sums that are merged, the digits and so value() are
// the same. A sum over pieces of a volume then equals the whole's bit for bit.
// A non-finite term makes value() NaN.
class ExactSum {
public:
  // Digits as doubles (each exact), then the non-finite flag: for an exchange.
  static constexpr std::size_t kDigits = 71, kParts = kDigits + 1;

  void add(double x) {
    if (!std::isfinite(x)) {
      nonFinite_ = true;
      return;
    }
    if (x == 0.0) return;
    int e;
    const double m = std::frexp(std::fabs(x), &e); // |x| = m 2^e, m in [1/2, 1)
    const auto mantissa = std::uint64_t(std::ldexp(m, 53));
    const int bit = e - 53 + kLowBit; // >= 0: the smallest denormal is 2^-1074
    const Wide v = Wide(mantissa) << (bit % 32);
    const std::int64_t sign = x < 0 ? -1 : 1;
    std::int64_t* d = digits_.data() + bit / 32;
    d[0] += sign * std::int64_t(std::uint64_t(v) & kMask);
    d[1] += sign * std::int64_t(std::uint64_t(v >> 32) & kMask);
    d[2] += sign * std::int64_t(std::uint64_t(v >> 64));
    if (++pending_ == kCarryEvery) carry();
  }
  void add(const ExactSum& other) {
    ExactSum o = other;
    o.carry();
    carry();
    for (std::size_t i = 0; i < kDigits; ++i)
      digits_[i] += o.digits_[i];
    nonFinite_ = nonFinite_ || o.nonFinite_;
    pending_ = 2; // as two adds
  }
  // The sum to within an ulp or two, from the digits alone.
  double value() const {
    if (nonFinite_) return NAN;
    ExactSum c = *this;
    c.carry();
    double s = 0.0;
    for (std::size_t i = 0; i < kDigits; ++i)
      if (c.digits_[i] != 0) s += std::ldexp(double(c.digits_[i]), int(32 * i) - kLowBit);
    return s;
  }
  std::array<double, kParts> parts() const {
    ExactSum c = *this;
    c.carry();
    std::array<double, kParts> p{};
    for (std::size_t i = 0; i < kDigits; ++i)
      p[i] = double(c.digits_[i]);
    p[kDigits] = nonFinite_ ? 1.0 : 0.0;
    return p;
  }
  static ExactSum fromParts(const double* p) {
    ExactSum s;
    for (std::size_t i = 0; i < kDigits; ++i)
      s.digits_[i] = std::int64_t(p[i]);
    s.nonFinite_ = p[kDigits] != 0.0;
    return s;
  }

private:
  __extension__ typedef unsigned __int128 Wide;
  static constexpr int kLowBit = 1152; // bit 0 weighs 2^-1152
  static constexpr std::uint64_t kMask = 0xffffffffu;
  static constexpr int kCarryEvery = 1 << 29; // adds of < 2^32 each that an int64 digit takes

  // Digits 0 .. kDigits - 2 into [0, 2^32), the top one signed: one form per value.
  void carry() {
    std::int64_t c = 0;
    for (std::size_t i = 0; i + 1 < kDigits; ++i) {
      const std::int64_t v = digits_[i] + c;
      digits_[i] = v & std::int64_t(kMask);
      c = v >> 32; // arithmetic: floor(v / 2^32)
    }
    digits_[kDigits - 1] += c;
    pending_ = 0;
  }

  std::array<std::int64_t, kDigits> digits_{};
  bool nonFinite_ = false;
  int pending_ = 0;
};

} // namespace schlieren
