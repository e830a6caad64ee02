#pragma once
// The camera behind the film, as a user sets it (the count law is in Sensor.h).

namespace schlieren {

// Counts within this share of a half (of the count) round up, as the half does.
inline constexpr double kHalfCountTolerance = 1e-9;

struct SensorSettings {
  int bitDepth = 12;                 // 8, 10, 12, 14 or 16
  double fullWellCapacity = 20000.0; // electrons at full scale
  double backgroundLevel = 0.5;      // share of full scale that undisturbed light reaches
  double gamma = 1.0;                // exponent of the count law
  double readNoise = 0.0;            // electrons RMS
  bool shotNoise = true;             // Poisson noise on the electrons
  int noiseSeed = 0;                 // any value; the same seed gives the same noise
  double fillFactor = 1.0;           // light-sensitive share of each pixel (the imager's)
  // Throws InvalidInput naming the first setting out of range (by its property
  // name: BitDepth, FullWellCapacity, ...), its range and its value.
  void validate() const;
  int maxCount() const { return (1 << bitDepth) - 1; }
};

} // namespace schlieren
