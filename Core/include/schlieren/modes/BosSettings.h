#pragma once
// The background-oriented schlieren setup: the background's distance and its
// pattern (Bos.h renders it).
#include <vector>

namespace schlieren {

// DotSize 0, the default, makes dots this many of the film's smaller pixel
// sides wide: big enough to be seen, small enough to show small shifts.
inline constexpr double kDefaultDotPixels = 3.0;
// The most dots under the film: each beam's record is clipped against every
// dot under it, about 50 ns a dot (1e9 took 55 s).
inline constexpr double kMaxPatternDots = 1e8;

struct BackgroundPattern {
  // Random dots: square cells of side dotSize (m; 0: kDefaultDotPixels) on a lattice
  // from the film window's corner, each a dark dot (0) with probability
  // dotDensity, else white (1); cell (i, j) draws from (seed, i, j) alone.
  double dotSize = 0.0;
  double dotDensity = 0.5;
  int seed = 0;
  // A greyscale image (imageWidth x imageHeight, u fastest, 0 .. 1) stretched
  // over the film window and mirrored beyond it; used when not empty.
  int imageWidth = 0, imageHeight = 0;
  std::vector<double> image;
};

struct BosSetup {
  double backgroundDistance = 0.5; // m before the volume's mid-plane, on the source side
  BackgroundPattern pattern;
  // Throws InvalidInput naming BackgroundDistance, DotSize, DotDensity,
  // PatternSeed or BackgroundImage.
  void validate() const;
};

} // namespace schlieren
