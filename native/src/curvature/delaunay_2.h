// Internal: 2D Delaunay triangulations for the test meshes of the curvature
// evaluation (implemented with CGAL in cgal/delaunay_2.cpp).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

namespace surfvol::detail {

// Counter-clockwise triangles (3 indices each) of the Delaunay triangulation
// of the points xy (x0 y0 x1 y1 ...), in general position.
std::vector<int32_t> delaunay_triangles(std::span<const double> xy);

// The Delaunay triangulation of the flat torus [0, period_x) x [0, period_y):
// points must lie in that rectangle, and the periods must be large compared
// with the spacing of the points (at least `margin` on each side is copied
// across). The result is a closed triangulation of the torus.
std::vector<int32_t> periodic_delaunay_triangles(std::span<const double> xy, double period_x, double period_y,
                                                 double margin);

}  // namespace surfvol::detail
