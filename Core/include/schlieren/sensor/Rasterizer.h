#pragma once
// Exact area-weighted rasterisation of triangles of uniform irradiance onto a
// pixel grid: each pixel receives power x (area of pixel and triangle) / (area
// of triangle), computed by polygon clipping (the box filter). Folded triangles
// (negative orientation, past a caustic) deposit the same way with |area|.
#include "schlieren/support/FixedFilm.h"
#include "schlieren/support/Point2.h"

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace schlieren {

// Pixel (i, j) covers [u0 + i du, u0 + (i+1) du] x [v0 + j dv, v0 + (j+1) dv].
// Only a centred square of fillFactor times its area senses light (the box
// deposit clips to it; impulse samples scale by it).
struct PixelGrid {
  int width = 0, height = 0;
  double u0 = 0, v0 = 0, du = 1, dv = 1;
  double fillFactor = 1.0;
};

// Signed area of triangle abc (positive counter-clockwise).
inline double signedArea(const Point2& a, const Point2& b, const Point2& c) {
  return 0.5 * ((b.u - a.u) * (c.v - a.v) - (c.u - a.u) * (b.v - a.v));
}

// Area of the part of triangle abc inside the rectangle [u0, u1] x [v0, v1].
double overlapArea(const Point2& a, const Point2& b, const Point2& c, double u0, double v0,
                   double u1, double v1);

// Adds the triangle's power to the power framebuffer (width x height, u fastest),
// restricted to pixel rows [rowBegin, rowEnd). Triangles with |area| at or
// below degenerateArea put all their power in the pixel holding their centroid.
// Each deposit below has a form for plain doubles and one for a FixedFilm.
void depositBox(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c, double power,
                double* framebuffer, int rowBegin, int rowEnd, double degenerateArea = 0.0);
void depositBox(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c, double power,
                FixedFilm& framebuffer, int rowBegin, int rowEnd, double degenerateArea = 0.0);

// Adds amplitude x the integral of cos(phase) over each pixel's part of the
// triangle (its sensitive square), the phase linear over the triangle with
// these values at a, b and c: exact for any phase gradient (see
// cosineIntegral in Rasterizer.cpp). Triangles of |area| at or below
// degenerateArea add nothing.
void depositCosine(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                   double amplitude, const std::array<double, 3>& phase, double* framebuffer,
                   int rowBegin, int rowEnd, double degenerateArea = 0.0);
void depositCosine(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                   double amplitude, const std::array<double, 3>& phase, FixedFilm& framebuffer,
                   int rowBegin, int rowEnd, double degenerateArea = 0.0);

// A field constant on each cell of the lattice with a corner at (u0, v0) and
// pitch (du, dv): value(i, j) on cell (i, j), any integers.
struct CellField {
  double u0 = 0, v0 = 0, du = 1, dv = 1;
  std::function<double(long, long)> value;
};

// The field's mean over triangle abc, exact (area-weighted by clipping); a
// triangle of zero area, or over more than 2^20 cells, takes the value of the
// cell holding its centroid.
double latticeMean(const Point2& a, const Point2& b, const Point2& c, const CellField& field);

// Adds to each pixel, for its part P of triangle abc (its sensitive square),
// area(P) x the field's mean over the image of P under the affine map taking
// a, b, c to A, B, C: the exact box filter of the field seen through a
// piecewise affine map.
void depositMapped(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                   const Point2& A, const Point2& B, const Point2& C, const CellField& field,
                   double* framebuffer, int rowBegin, int rowEnd);
void depositMapped(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                   const Point2& A, const Point2& B, const Point2& C, const CellField& field,
                   FixedFilm& framebuffer, int rowBegin, int rowEnd);

// Impulse sampling for comparison: every pixel whose centre lies inside the
// triangle gets irradiance x pixel area, with irradiance = power / |area|.
void depositImpulse(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                    double power, double* framebuffer, int rowBegin, int rowEnd);
void depositImpulse(const PixelGrid& g, const Point2& a, const Point2& b, const Point2& c,
                    double power, FixedFilm& framebuffer, int rowBegin, int rowEnd);

} // namespace schlieren
