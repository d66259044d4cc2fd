// Polylines in space: the output of the drawing algorithms (curvature
// glyphs, feature lines, lines of curvature), and an OBJ writer for them.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace surfvol {

// Polyline i runs through points [offsets[i], offsets[i + 1]) (3 doubles each).
struct Polylines {
  std::vector<double> points;
  std::vector<uint32_t> offsets{0};

  std::size_t size() const { return offsets.size() - 1; }
  std::size_t num_points() const { return points.size() / 3; }
};

// Pairs of point indices joining consecutive points of every polyline
// (2 per segment), e.g. the edges of a mesh that draws them.
std::vector<int32_t> polyline_segments(const Polylines& lines);

// Wavefront OBJ with one object ("o name") per group and one "l" element
// per polyline (Blender, MeshLab and ParaView import them as edges).
struct NamedPolylines {
  std::string name;
  const Polylines* lines;
};
void write_obj_polylines(const std::string& path, std::span<const NamedPolylines> groups);

}  // namespace surfvol
