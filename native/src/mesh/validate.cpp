#include <cmath>
#include <string>

#include "surfvol/errors.h"
#include "surfvol/mesh.h"

namespace surfvol {

void validate_mesh(MeshView mesh) {
  if (mesh.positions.size() % 3 != 0)
    throw InvalidInput("positions must hold 3 values per vertex, got " + std::to_string(mesh.positions.size()));
  if (mesh.triangles.size() % 3 != 0)
    throw InvalidInput("triangles must hold 3 indices per triangle, got " + std::to_string(mesh.triangles.size()));
  if (mesh.num_vertices() == 0) throw InvalidInput("empty mesh: no vertices");
  if (mesh.num_triangles() == 0) throw InvalidInput("empty mesh: no triangles");
  if (mesh.num_vertices() > std::size_t(INT32_MAX))
    throw InvalidInput("too many vertices for int32 indices: " + std::to_string(mesh.num_vertices()));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    if (!std::isfinite(mesh.positions[i]))
      throw InvalidInput("vertex " + std::to_string(i / 3) + " has a non-finite coordinate (" +
                         std::to_string(mesh.positions[i]) + ")");
  const auto n = int64_t(mesh.num_vertices());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    if (mesh.triangles[i] < 0 || mesh.triangles[i] >= n)
      throw InvalidInput("triangle " + std::to_string(i / 3) + " corner " + std::to_string(i % 3) +
                         " references vertex " + std::to_string(mesh.triangles[i]) + ", but the mesh has " +
                         std::to_string(n) + " vertices");
}

void validate_vertex_normals(MeshView mesh, std::span<const double> normals) {
  if (normals.size() != mesh.positions.size())
    throw InvalidInput("normals must hold 3 values per vertex (" + std::to_string(mesh.positions.size()) +
                       " values), got " + std::to_string(normals.size()));
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (!std::isfinite(normals[i]))
      throw InvalidInput("normal of vertex " + std::to_string(i / 3) + " has a non-finite component");
}

}  // namespace surfvol
