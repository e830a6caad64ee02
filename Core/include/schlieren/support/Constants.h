#pragma once
// Mathematical and physical constants, each defined once.

namespace schlieren {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kUniversalGasConstant = 8.314462618; // J/(mol K), exact since 2019 SI

} // namespace schlieren
