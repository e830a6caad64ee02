#pragma once
// Small value type for points and directions in world space (metres).
#include <cmath>
#include <utility>

namespace schlieren {

struct Vec3 {
  double x = 0, y = 0, z = 0;

  constexpr Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}

  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr Vec3& operator+=(const Vec3& b) {
    x += b.x, y += b.y, z += b.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& b) {
    x -= b.x, y -= b.y, z -= b.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s, y *= s, z *= s;
    return *this;
  }
  bool hasNaN() const { return !(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)); }
};

constexpr Vec3 operator+(Vec3 a, const Vec3& b) {
  return a += b;
}
constexpr Vec3 operator-(Vec3 a, const Vec3& b) {
  return a -= b;
}
constexpr Vec3 operator-(const Vec3& a) {
  return {-a.x, -a.y, -a.z};
}
constexpr Vec3 operator*(double s, Vec3 a) {
  return a *= s;
}
constexpr Vec3 operator*(Vec3 a, double s) {
  return a *= s;
}
constexpr double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(const Vec3& a) {
  return std::sqrt(dot(a, a));
}
inline Vec3 normalize(const Vec3& a) {
  return a * (1.0 / length(a));
}

// Axis-aligned box [lo, hi] in world space.
struct Box {
  Vec3 lo, hi;
  constexpr bool contains(const Vec3& p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
};

// Exact slab intersection of the line p + t d with a box. Returns false when the
// line misses it; otherwise [tEnter, tExit] (tEnter may be negative if p is inside).
inline bool intersectBox(const Box& b, const Vec3& p, const Vec3& d, double& tEnter,
                         double& tExit) {
  double t0 = -INFINITY, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const double pa = p[a], da = d[a], lo = b.lo[a], hi = b.hi[a];
    if (da == 0.0) {
      if (pa < lo || pa > hi) return false;
      continue;
    }
    const double inv = 1.0 / da;
    double ta = (lo - pa) * inv, tb = (hi - pa) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = ta > t0 ? ta : t0;
    t1 = tb < t1 ? tb : t1;
  }
  if (t0 > t1) return false;
  tEnter = t0;
  tExit = t1;
  return true;
}

// For p inside the box: the face where p + t d leaves it (axis, plane
// coordinate) and the distance t >= 0. False if d is zero.
inline bool exitFace(const Box& b, const Vec3& p, const Vec3& d, int& axis, double& plane,
                     double& t) {
  t = INFINITY;
  axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) continue;
    const double face = d[a] > 0 ? b.hi[a] : b.lo[a];
    const double ta = (face - p[a]) / d[a];
    if (ta < t) t = ta, axis = a, plane = face;
  }
  if (axis < 0) return false;
  if (t < 0) t = 0;
  return true;
}

// Nearest t > tMin where p + t d meets the sphere |x - centre| = radius (d unit);
// false if it does not.
inline bool intersectSphere(const Vec3& centre, double radius, const Vec3& p, const Vec3& d,
                            double& t, double tMin = 0.0) {
  const Vec3 oc = p - centre;
  const double b = dot(oc, d), c = dot(oc, oc) - radius * radius;
  const double disc = b * b - c;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  // Citardauq form for the near root keeps precision when b^2 >> c.
  const double q = b > 0 ? -(b + s) : -(b - s);
  double ta = q, tb = (q != 0.0) ? c / q : -b;
  if (ta > tb) std::swap(ta, tb);
  if (ta > tMin) {
    t = ta;
    return true;
  }
  if (tb > tMin) {
    t = tb;
    return true;
  }
  return false;
}

} // namespace schlieren
