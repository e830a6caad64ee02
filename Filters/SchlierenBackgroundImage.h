#pragma once
// The background-oriented schlieren's image background from a PNG file, as
// the core takes it: grey levels 0 .. 1, u (the image's x) fastest, from its
// bottom row. Internal to the filter.
#include "schlieren/modes/Bos.h"

#include <string>

namespace schlierenvtk {

// Throws InvalidInput naming BackgroundImage if the file cannot be read as a
// PNG. Colour images give their luminance (Rec. 601 weights); alpha is left out.
schlieren::BackgroundPattern ReadBackgroundImage(const std::string& fileName);

} // namespace schlierenvtk
