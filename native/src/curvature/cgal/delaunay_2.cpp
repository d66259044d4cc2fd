// 2D Delaunay triangulations with CGAL (Delaunay_triangulation_2, exact
// predicates), for the "perturbed grid + Delaunay" test meshes of thesis
// Section 3.3.
//
// The torus is periodic in both parameters. Instead of CGAL's periodic
// triangulation (which wants a square domain) the points are copied across
// every side by `margin` and triangulated in the plane; of the copies of
// each periodic triangle, exactly one has its centroid in the half-open
// domain [0, px) x [0, py), and that one is kept, with its corners mapped
// back to the original points. Triangles whose circumcircles fit inside
// the margin are exactly those of the periodic Delaunay triangulation.
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <utility>

#include "curvature/delaunay_2.h"

namespace surfvol::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int32_t, Kernel>;
using DataStructure = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, DataStructure>;
using IndexedPoint = std::pair<Kernel::Point_2, int32_t>;

}  // namespace

std::vector<int32_t> delaunay_triangles(std::span<const double> xy) {
  std::vector<IndexedPoint> points;
  points.reserve(xy.size() / 2);
  for (std::size_t i = 0; i < xy.size() / 2; ++i) points.emplace_back(Kernel::Point_2(xy[2 * i], xy[2 * i + 1]), int32_t(i));
  const Delaunay dt(points.begin(), points.end());
  std::vector<int32_t> triangles;
  triangles.reserve(6 * points.size());
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)  // CGAL faces are counter-clockwise
    for (int k = 0; k < 3; ++k) triangles.push_back(f->vertex(k)->info());
  return triangles;
}

std::vector<int32_t> periodic_delaunay_triangles(std::span<const double> xy, double px, double py, double margin) {
  std::vector<IndexedPoint> points;
  const std::size_t n = xy.size() / 2;
  points.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy) {
        const double x = xy[2 * i] + sx * px, y = xy[2 * i + 1] + sy * py;
        if (x >= -margin && x < px + margin && y >= -margin && y < py + margin)
          points.emplace_back(Kernel::Point_2(x, y), int32_t(i));
      }
  const Delaunay dt(points.begin(), points.end());
  std::vector<int32_t> triangles;
  triangles.reserve(6 * n);
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    double cx = 0, cy = 0;
    for (int k = 0; k < 3; ++k) {
      cx += f->vertex(k)->point().x() / 3;
      cy += f->vertex(k)->point().y() / 3;
    }
    if (cx < 0 || cx >= px || cy < 0 || cy >= py) continue;
    for (int k = 0; k < 3; ++k) triangles.push_back(f->vertex(k)->info());
  }
  return triangles;
}

}  // namespace surfvol::detail
