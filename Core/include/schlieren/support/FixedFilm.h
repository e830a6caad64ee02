#pragma once
// A framebuffer whose pixels sum in fixed point: every deposit is rounded
// once to a multiple of the film's unit and added as an integer, so that a
// pixel's value does not depend on the order of its terms, nor on how they
// were split between partial films that are merged (ranks that each deposit
// their own beams). The unit is 2^-61 of the largest sum a pixel can reach
// (rounded up to a power of two); the 128-bit cells leave 2^66 times that of
// headroom, so no pixel overflows. The rounding moves a deposit by at most
// half a unit: 2^-62 of the launched power, 1e-12 of a mean pixel's value on
// a 2048^2 film.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace schlieren {

class FixedFilm {
public:
  // An exchange carries a cell as this many 32-bit limbs (each exact in a
  // double, so that sums of them over up to 2^21 ranks stay exact).
  static constexpr std::size_t kLimbs = 4;

  FixedFilm() = default;
  // `pixels` cells of 0; `bound`: the largest |sum| a pixel can reach (> 0).
  FixedFilm(std::size_t pixels, double bound);

  bool empty() const { return cells_.empty(); }
  std::size_t size() const { return cells_.size(); }
  double unit() const { return unit_; }

  void add(std::size_t k, double x) {
    const double v = x * scale_;
    if (std::fabs(v) < 0x1p62)
      cells_[k] += Cell(std::llround(v));
    else if (std::isfinite(v))
      cells_[k] += Cell(std::nearbyint(v));
    else
      nonFinite_ = true;
  }
  // Pixel k's sum (NaN on every pixel once a deposit was not finite).
  double value(std::size_t k) const {
    return nonFinite_ ? NAN : std::ldexp(double(cells_[k]), unitExponent_);
  }
  // Every pixel's sum, exactly as value() gives it.
  std::vector<double> values() const;

  // The cells as kLimbs doubles each (then the non-finite flag), and back
  // from the limbs summed over the ranks: the merged film.
  std::vector<double> limbs() const;
  void setFromLimbs(const std::vector<double>& summed);

private:
  __extension__ typedef __int128 Cell;
  std::vector<Cell> cells_;
  double scale_ = 0; // units per unit of value
  double unit_ = 0;
  int unitExponent_ = 0; // unit = 2^unitExponent_
  bool nonFinite_ = false;
};

} // namespace schlieren
