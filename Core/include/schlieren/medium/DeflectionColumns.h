#pragma once
// Where a medium can bend light, column by column: across the view axis the
// volume is cut into tiles, along it into layers of cells, and each tile's
// layer holds an upper bound of |grad n| anywhere in it. A ray's deflection
// and displacement then follow from the layers it can cross (see
// columnDisplacements in the imager), not from the strongest gradient of the
// whole volume.
#include <array>
#include <cstddef>
#include <vector>

namespace schlieren {

struct DeflectionColumns {
  int axis = 2;                         // world axis along the layers
  std::array<int, 2> uv{0, 1};          // world axes of the tiles (the image axes)
  std::array<int, 2> tiles{0, 0};       // tiles along uv
  std::array<double, 2> origin{0, 0};   // world (u, v) of tile (0, 0)'s low corner, m
  std::array<double, 2> tileSize{0, 0}; // m
  int layers = 0;
  double layerOrigin = 0, layerSize = 0; // world position of layer 0's low face, layer depth, m
  double lowestIndex = 0;                // n is at least this everywhere
  // layers x tiles[1] x tiles[0], tile u fastest: in the tile's part of the
  // layer, the gradient across the axis (|(dn/du, dn/dv)|, 1/m) and along it
  // (|dn/dz|) are at most these. Light along the axis turns with the first;
  // tilted by theta, with at most sin(theta) of the second besides.
  std::vector<float> across, along;
  // Signed, as across, per image axis s (world axis uv[s]): dn/du_s is at
  // most rise(s) and at least -fall(s) (both >= 0) in the tile's part of the
  // layer. Light bends towards higher n, so a column whose n never rises
  // along +u_s bends next to none of its light that way. Empty: unknown (the
  // displacement then follows from across alone).
  std::vector<float> riseU, fallU, riseV, fallV;
  std::vector<float>& rise(int s) { return s == 0 ? riseU : riseV; }
  std::vector<float>& fall(int s) { return s == 0 ? fallU : fallV; }
  const std::vector<float>& rise(int s) const { return s == 0 ? riseU : riseV; }
  const std::vector<float>& fall(int s) const { return s == 0 ? fallU : fallV; }
  std::size_t index(int layer, int tu, int tv) const {
    return (std::size_t(layer) * std::size_t(tiles[1]) + std::size_t(tv)) * std::size_t(tiles[0]) +
           std::size_t(tu);
  }
};

} // namespace schlieren
