#pragma once
// How a field given on an unstructured or composite mesh is reconstructed on
// the lattice the tracer follows (ScatteredFit.h), and which gaps in the mesh
// are solid bodies (SolidBodies.h).
namespace schlieren {

// Which regions inside the data's bounds that no cell fills block light.
enum class SolidBodies {
  // Gaps the mesh surrounds (touching no face of the bounds except the two
  // the light crosses, as a 2D model between windows does), and gaps whose
  // outline along the view is convex (a step or a wedge on a wall). Other gaps
  // (the corners between a curved outer boundary and its box) are gas.
  Automatic,
  AllGaps, // every region that no cell fills
  None,    // none: the gaps are gas, continued smoothly from the flow
};
inline constexpr int kSolidBodiesCount = 3;

struct ReconstructionSettings {
  // The lattice's spacing, dataset units; 0: the data's own cell size
  // (typicalSampleSpacing).
  double spacing = 0;
  SolidBodies solidBodies = SolidBodies::Automatic;
  // 0: automatic (nested levels where the samples' spacings differ a lot and
  // the spacing is automatic, GradedLevels.h; one lattice otherwise); 1: one
  // lattice; 2 .. kMaxGradedLevels: levels, at most that many.
  int levels = 0;
  // The moving-least-squares basis's polynomial degree, 2 or 3
  // (ScatteredSamples::degree).
  int degree = 2;
};

} // namespace schlieren
