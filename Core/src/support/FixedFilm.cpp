#include "schlieren/support/FixedFilm.h"

#include "schlieren/support/Error.h"

namespace schlieren {

FixedFilm::FixedFilm(std::size_t pixels, double bound) : cells_(pixels, 0) {
  if (!(bound > 0 && std::isfinite(bound)))
    throw InvalidInput("a film's bound must be finite and > 0");
  int e;
  std::frexp(bound, &e); // bound <= 2^e
  unitExponent_ = e - 61;
  unit_ = std::ldexp(1.0, unitExponent_);
  scale_ = std::ldexp(1.0, -unitExponent_);
}

std::vector<double> FixedFilm::values() const {
  std::vector<double> out(cells_.size());
  for (std::size_t k = 0; k < cells_.size(); ++k)
    out[k] = value(k);
  return out;
}

std::vector<double> FixedFilm::limbs() const {
  std::vector<double> out(kLimbs * cells_.size() + 1);
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    // Two's complement: the low limbs unsigned, the top one signed.
    __extension__ unsigned __int128 c = (unsigned __int128)cells_[k];
    for (std::size_t l = 0; l + 1 < kLimbs; ++l, c >>= 32)
      out[kLimbs * k + l] = double(std::uint32_t(c));
    out[kLimbs * k + kLimbs - 1] = double(std::int32_t(std::uint32_t(c)));
  }
  out.back() = nonFinite_ ? 1.0 : 0.0;
  return out;
}

void FixedFilm::setFromLimbs(const std::vector<double>& summed) {
  if (summed.size() != kLimbs * cells_.size() + 1)
    throw InvalidInput("a merged film's limbs do not match its pixels");
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    Cell c = 0;
    for (std::size_t l = kLimbs; l-- > 0;)
      c = c * Cell(std::int64_t(1) << 32) + Cell(std::int64_t(summed[kLimbs * k + l]));
    cells_[k] = c;
  }
  nonFinite_ = summed.back() != 0.0;
}

} // namespace schlieren
