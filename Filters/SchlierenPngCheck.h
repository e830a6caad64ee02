#pragma once
// A PNG file's structure checked before a PNG reader sees it: libpng (through
// vtkPNGReader) takes the process down on some malformed files (a truncated
// file, a corrupt compressed stream). Internal to the filter.
#include <cstdint>
#include <string>

namespace schlierenvtk {

// The largest background image read: larger files are refused, not read.
constexpr std::uint64_t kPngMaxFileBytes = 256ull << 20; // 256 MiB
constexpr std::uint64_t kPngMaxSide = 16384;             // pixels
constexpr std::uint64_t kPngMaxPixels = 64ull << 20;     // 67 million

// What is wrong with the file, or "" if it is a whole, readable PNG: the
// signature, every chunk's length and CRC, the header's size, bit depth and
// colour type, a palette where one is needed, the compressed image data
// inflated to exactly the rows the header gives (each with a valid filter),
// and the end chunk.
std::string PngProblem(const std::string& fileName);

} // namespace schlierenvtk
