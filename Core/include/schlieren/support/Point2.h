#pragma once
// A point on a plane across the light (the film, the cutoff plane), in image
// axes (u, v), metres.

namespace schlieren {

struct Point2 {
  double u = 0, v = 0;
};

} // namespace schlieren
