#include "VtiReader.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace bench {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

// The value of attribute `name` in the tag starting at `tagStart`.
std::string attribute(const std::string& text, std::size_t tagStart, const std::string& name,
                      const std::string& path) {
  const std::size_t tagEnd = text.find('>', tagStart);
  const std::string key = " " + name + "=\"";
  const std::size_t a = text.find(key, tagStart);
  if (a == std::string::npos || a > tagEnd) fail(path, "no attribute " + name);
  const std::size_t b = text.find('"', a + key.size());
  return text.substr(a + key.size(), b - a - key.size());
}

std::vector<unsigned char> decodeBase64(const std::string& s, std::size_t begin, std::size_t end) {
  static const auto table = [] {
    std::array<int, 256> t{};
    t.fill(-1);
    const char* c = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 64; ++i)
      t[std::size_t(static_cast<unsigned char>(c[i]))] = i;
    return t;
  }();
  std::vector<unsigned char> out;
  out.reserve((end - begin) * 3 / 4);
  std::uint32_t acc = 0;
  int bits = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const int v = table[static_cast<unsigned char>(s[i])];
    if (v < 0) continue; // whitespace and '=' padding
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

} // namespace

VtiVolume readVti(const std::string& path, const std::string& arrayName) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();

  const std::size_t file = text.find("<VTKFile");
  if (file == std::string::npos) fail(path, "not a VTK XML file");
  if (attribute(text, file, "type", path) != "ImageData") fail(path, "not ImageData");
  if (attribute(text, file, "byte_order", path) != "LittleEndian") fail(path, "not little-endian");
  if (attribute(text, file, "header_type", path) != "UInt64") fail(path, "header_type not UInt64");
  if (text.find("compressor=", file) < text.find('>', file)) fail(path, "compressed data");

  const std::size_t image = text.find("<ImageData");
  if (image == std::string::npos) fail(path, "no ImageData element");
  VtiVolume vol;
  std::istringstream ext(attribute(text, image, "WholeExtent", path)),
      org(attribute(text, image, "Origin", path)), spc(attribute(text, image, "Spacing", path));
  int e[6];
  for (int& x : e)
    ext >> x;
  org >> vol.grid.origin.x >> vol.grid.origin.y >> vol.grid.origin.z;
  spc >> vol.grid.spacing.x >> vol.grid.spacing.y >> vol.grid.spacing.z;
  if (!ext || !org || !spc) fail(path, "unreadable extent, origin or spacing");
  for (int a = 0; a < 3; ++a)
    vol.grid.dims[std::size_t(a)] = e[2 * a + 1] - e[2 * a] + 1;
  // World position of point (0,0,0) is origin + extent_min * spacing.
  vol.grid.origin = {vol.grid.origin.x + e[0] * vol.grid.spacing.x,
                     vol.grid.origin.y + e[2] * vol.grid.spacing.y,
                     vol.grid.origin.z + e[4] * vol.grid.spacing.z};
  vol.grid.validate();

  std::size_t arr = text.find("<DataArray");
  while (arr != std::string::npos && attribute(text, arr, "Name", path) != arrayName)
    arr = text.find("<DataArray", arr + 1);
  if (arr == std::string::npos) fail(path, "no array named " + arrayName);
  if (attribute(text, arr, "type", path) != "Float32") fail(path, arrayName + " is not Float32");
  if (attribute(text, arr, "format", path) != "binary") fail(path, arrayName + " is not inline");
  if (attribute(text, arr, "NumberOfComponents", path) != "1")
    fail(path, arrayName + " has more than one component");
  const std::size_t begin = text.find('>', arr) + 1, end = text.find("</DataArray>", begin);
  if (end == std::string::npos) fail(path, "unterminated DataArray");
  // One base64 block: a UInt64 byte count, then the raw values.
  const std::vector<unsigned char> bytes = decodeBase64(text, begin, end);
  std::uint64_t count = 0;
  if (bytes.size() < 8) fail(path, "truncated data");
  std::memcpy(&count, bytes.data(), 8);
  const std::size_t n = vol.grid.sampleCount();
  if (count != n * 4 || bytes.size() < 8 + count)
    fail(path, "data holds " + std::to_string(count) + " bytes, expected " + std::to_string(n * 4));
  vol.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float f;
    std::memcpy(&f, bytes.data() + 8 + 4 * i, 4);
    vol.values[i] = f;
  }
  return vol;
}

} // namespace bench
