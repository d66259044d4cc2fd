// Triangle meshes as flat arrays: the public boundary of every capability.
//
// positions: 3n doubles (x0 y0 z0 x1 ...), triangles: 3m int32 vertex indices.
// OpenMesh is used inside the core where half-edge navigation is needed; it is
// never forced on callers.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace surfvol {

// Borrowed view of a triangle mesh; the caller keeps the arrays alive.
struct MeshView {
  std::span<const double> positions;   // 3 * num_vertices()
  std::span<const int32_t> triangles;  // 3 * num_triangles()

  std::size_t num_vertices() const { return positions.size() / 3; }
  std::size_t num_triangles() const { return triangles.size() / 3; }
};

// Owning triangle mesh, as read from a file.
struct Mesh {
  std::vector<double> positions;
  std::vector<int32_t> triangles;
  std::size_t polygons_triangulated = 0;  // input faces with more than 3 corners (fan-split)

  MeshView view() const { return {positions, triangles}; }
};

// Throws InvalidInput unless the mesh has at least one vertex and one
// triangle, sizes divisible by 3, finite coordinates and indices in range.
// Names the first offending vertex or triangle.
void validate_mesh(MeshView mesh);

// Throws InvalidInput unless `normals` holds 3 * num_vertices finite values.
void validate_vertex_normals(MeshView mesh, std::span<const double> normals);

enum class NormalWeighting {
  Area,   // triangle normals weighted by triangle area (the thesis' choice)
  Angle,  // weighted by the corner angle (Thürmer & Wüthrich 1998)
};

// Unit vertex normals (3n). Vertices with no triangle or a vanishing sum get
// the zero vector. `threads` = 0 uses all cores.
std::vector<double> vertex_normals(MeshView mesh, NormalWeighting weighting, int threads = 0);

// Averages per-corner normals (3 per triangle corner, 9m values, e.g.
// Blender's custom split normals) into unit vertex normals.
std::vector<double> vertex_normals_from_corners(MeshView mesh, std::span<const double> corner_normals);

// Ordered 1-rings of a manifold triangle mesh in compressed rows. For an
// interior vertex the ring is cyclic; for a boundary vertex it runs from one
// boundary neighbour to the other.
struct VertexRings {
  std::vector<uint32_t> offsets;    // n + 1
  std::vector<int32_t> neighbours;  // in fan order
  std::vector<uint8_t> boundary;    // n: 1 if the ring is open

  std::size_t num_vertices() const { return boundary.size(); }
  std::span<const int32_t> ring(std::size_t v) const {
    return {neighbours.data() + offsets[v], neighbours.data() + offsets[v + 1]};
  }
};

// Builds the rings; orientation of the triangles does not matter. Throws
// InvalidInput naming the vertex if its triangles form more than one fan
// (non-manifold vertex), an edge at it has more than two triangles, or a
// triangle repeats a vertex. Isolated vertices get an empty ring.
VertexRings vertex_rings(MeshView mesh, int threads = 0);

// Reads OFF, OBJ, PLY (ASCII or binary) and STL through OpenMesh's readers.
// Polygons are fan-triangulated, vertex order is kept. Throws ParseError
// for missing, unknown or corrupt files. Non-manifold input is kept as is.
Mesh read_mesh(const std::string& path);

// A named per-vertex property for write_ply: `components` floats per vertex.
struct VertexProperty {
  std::string name;
  std::span<const double> values;  // components * num_vertices
  int components = 1;
};

// Writes a binary little-endian PLY with positions, triangles and float
// vertex properties (vector properties as name_x, name_y, name_z).
void write_ply(const std::string& path, MeshView mesh, const std::vector<VertexProperty>& properties);

// Maps values to RGBA colours (4 floats each, linear in [0,1]) with a
// diverging blue-white-red map: vmin -> blue, (vmin+vmax)/2 -> white,
// vmax -> red. Non-finite values map to grey.
std::vector<float> diverging_colors(std::span<const double> values, double vmin, double vmax);

// Maps values to RGBA colours with the rainbow of the thesis' error
// pictures (Figure 8.1): vmin -> blue, then cyan, green, yellow, vmax (and
// above) -> red. Non-finite values map to grey.
std::vector<float> rainbow_colors(std::span<const double> values, double vmin, double vmax);

// A symmetric colour range [-r, r] where r is the `percentile` (0..100) of
// |values| over finite values; robust against a few extreme vertices.
double symmetric_range(std::span<const double> values, double percentile);

}  // namespace surfvol
