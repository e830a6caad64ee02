#pragma once
// A reader for exactly one flavour of VTK XML ImageData: one point array,
// Float32, inline base64 (format="binary", uncompressed), little-endian,
// UInt64 headers — the layout of Data/demo_volume.vti. Anything else is
// rejected with a message rather than misread.
#include "schlieren/medium/Grid.h"

#include <string>
#include <vector>

namespace bench {

struct VtiVolume {
  schlieren::UniformGrid grid; // point-centred
  std::vector<double> values;  // x fastest
};

// Throws std::runtime_error naming what it could not read.
VtiVolume readVti(const std::string& path, const std::string& arrayName);

} // namespace bench
