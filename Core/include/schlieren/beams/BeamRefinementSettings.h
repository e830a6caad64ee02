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

} // namespace schlieren
