// Binary little-endian PLY with float vertex properties: the CLI's output,
// readable by Blender, MeshLab, ParaView and OpenMesh.
#include <bit>
#include <cstring>
#include <fstream>

#include "surfvol/errors.h"
#include "surfvol/mesh.h"

namespace surfvol {

static_assert(std::endian::native == std::endian::little, "write_ply assumes a little-endian host");

void write_ply(const std::string& path, MeshView mesh, const std::vector<VertexProperty>& properties) {
  validate_mesh(mesh);
  const std::size_t n = mesh.num_vertices();
  for (const auto& p : properties)
    if (p.components < 1 || p.values.size() != std::size_t(p.components) * n)
      throw InvalidInput("vertex property '" + p.name + "' must hold " + std::to_string(p.components) +
                         " values per vertex, got " + std::to_string(p.values.size()));
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error("cannot write '" + path + "'");
  out << "ply\nformat binary_little_endian 1.0\ncomment written by surfvol\n";
  out << "element vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\n";
  static const char* axes[] = {"_x", "_y", "_z", "_w"};
  for (const auto& p : properties)
    for (int c = 0; c < p.components; ++c)
      out << "property float " << p.name << (p.components == 1 ? "" : axes[std::min(c, 3)]) << "\n";
  out << "element face " << mesh.num_triangles() << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::vector<char> row;
  for (std::size_t v = 0; v < n; ++v) {
    row.clear();
    auto put = [&](double value) {
      const float f = float(value);
      const char* b = reinterpret_cast<const char*>(&f);
      row.insert(row.end(), b, b + 4);
    };
    for (int k = 0; k < 3; ++k) put(mesh.positions[3 * v + k]);
    for (const auto& p : properties)
      for (int c = 0; c < p.components; ++c) put(p.values[std::size_t(p.components) * v + c]);
    out.write(row.data(), std::streamsize(row.size()));
  }
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    char face[13];
    face[0] = 3;
    std::memcpy(face + 1, &mesh.triangles[3 * t], 12);
    out.write(face, 13);
  }
  if (!out) throw Error("failed writing '" + path + "' (disk full?)");
}

}  // namespace surfvol
