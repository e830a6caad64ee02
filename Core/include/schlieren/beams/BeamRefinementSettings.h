#pragma once
// Whether and how far the beam mesh is refined where the film shows its error
// (BeamRefinement.h).

namespace schlieren {

enum class BeamRefinementMode { Uniform, Adaptive };

struct BeamRefinementSettings {
  BeamRefinementMode mode = BeamRefinementMode::Uniform;
  double tolerance = 0.01; // estimated irradiance error, units of the undisturbed background
  int maxLevels = 3;       // a level halves a beam's edges (two bisections)
  void validate() const;   // throws InvalidInput naming RefinementTolerance, MaxRefinementLevels
};

inline constexpr int kMaxRefinementLevels = 12;
// Refined beams stop at 1/1024 of a pixel's side (BeamSubdivision x
// 2^MaxRefinementLevels at most this): finer ones change no pixel but a
// caustic's, and a tolerance nothing meets would bisect every beam that far.
inline constexpr int kFinestBeamsPerPixel = 1024;

} // namespace schlieren
