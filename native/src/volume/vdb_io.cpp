// OpenVDB files (.vdb), the volume format of Blender, Houdini and most film
// tools, through Debian's libopenvdb (the library Blender itself links).
// A sparse VDB grid becomes a dense Volume over the bounding box of its
// active voxels; a Volume becomes a float grid. OpenVDB puts voxel (i, j, k)
// at index-space point (i, j, k), mapped to world space by the grid's
// transform, so a Volume's sample (i, j, k) at origin + (i, j, k) * spacing
// is voxel (i, j, k) of a grid scaled by spacing and translated by origin.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include <cmath>
#include <mutex>
#include <string>

#include "surfvol/errors.h"
#include "surfvol/volume.h"

namespace surfvol {
namespace {

// OpenVDB's grid and map types must be registered once per process.
void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

// The dense samples cap: 2^31 floats are 8 GiB; a sparse grid whose active
// voxels lie far apart would otherwise ask for more memory than exists.
constexpr std::size_t kMaxDenseSamples = std::size_t(1) << 31;

// "name (type)" of every grid in the file, for error messages.
std::string grid_list(const openvdb::GridPtrVec& grids) {
  std::string s;
  for (const auto& g : grids) s += (s.empty() ? "" : ", ") + g->getName() + " (" + g->valueType() + ")";
  return s.empty() ? "none" : s;
}

// The grid to read: `name`, or else "density" (Blender's default), or else
// the first float or double grid.
openvdb::GridBase::Ptr pick_grid(const openvdb::GridPtrVec& grids, const std::string& name, const std::string& path) {
  auto scalar = [](const openvdb::GridBase::Ptr& g) {
    return g->isType<openvdb::FloatGrid>() || g->isType<openvdb::DoubleGrid>();
  };
  auto named = [&](const std::string& n) -> openvdb::GridBase::Ptr {
    for (const auto& g : grids)
      if (g->getName() == n) return g;
    return nullptr;
  };
  if (!name.empty()) {
    const auto g = named(name);
    if (!g) throw ParseError(path + ": no grid named '" + name + "'; the file holds " + grid_list(grids));
    if (!scalar(g))
      throw ParseError(path + ": grid '" + name + "' holds " + g->valueType() +
                       " values; surfvol reads float or double grids");
    return g;
  }
  if (const auto g = named("density"); g && scalar(g)) return g;
  for (const auto& g : grids)
    if (scalar(g)) return g;
  throw ParseError(path + ": no float or double grid; the file holds " + grid_list(grids));
}

// The grid's values in `box` into v.values (sized for the box). LayoutXYZ:
// x fastest, as a Volume stores its samples. Voxels inside the box that are
// not active get the tree's inactive values there (usually the background).
void copy_to_volume(const openvdb::FloatGrid& grid, const openvdb::CoordBBox& box, Volume& v) {
  openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box, v.values.data());  // no second copy
  openvdb::tools::copyToDense(grid, dense);
}

void copy_to_volume(const openvdb::DoubleGrid& grid, const openvdb::CoordBBox& box, Volume& v) {
  openvdb::tools::Dense<double, openvdb::tools::LayoutXYZ> dense(box);
  openvdb::tools::copyToDense(grid, dense);
  const double* data = dense.data();
  for (std::size_t i = 0; i < v.values.size(); ++i) v.values[i] = static_cast<float>(data[i]);
}

}  // namespace

Volume read_vdb(const std::string& path, const std::string& grid_name) {
  initialize_openvdb();
  openvdb::GridPtrVec grids;
  try {
    openvdb::io::File file(path);
    file.open(false);  // no delayed loading: the file may change after reading
    grids = *file.getGrids();
    file.close();
  } catch (const openvdb::Exception& e) {
    throw ParseError(path + ": cannot read as OpenVDB: " + e.what());
  }
  const openvdb::GridBase::Ptr grid = pick_grid(grids, grid_name, path);
  const std::string where = path + ": grid '" + grid->getName() + "'";
  // Only axis-aligned grids with positive voxel sizes are Volumes: the map
  // must be linear with a diagonal matrix (scale and translation).
  const openvdb::math::Transform& transform = grid->transform();
  if (!transform.isLinear()) throw ParseError(where + " has a non-linear (" + transform.mapType() + ") transform");
  const openvdb::Mat4d m = transform.baseMap()->getAffineMap()->getMat4();
  Volume v;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      if (r != c && m(r, c) != 0)
        throw ParseError(where + " is rotated or sheared; surfvol reads axis-aligned grids only");
    if (!(m(r, r) > 0) || !std::isfinite(m(r, r)))
      throw ParseError(where + ": voxel size " + std::to_string(m(r, r)) + " on axis " + std::to_string(r) +
                       " is not positive");
    v.spacing[std::size_t(r)] = m(r, r);
  }
  const openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
  if (box.empty()) throw ParseError(where + " has no active voxels");
  const openvdb::Coord extent = box.dim();
  for (int a = 0; a < 3; ++a) v.dims[std::size_t(a)] = std::size_t(extent[a]);
  if (v.num_samples() > kMaxDenseSamples)
    throw InvalidInput(where + ": its active voxels span " + std::to_string(v.dims[0]) + " x " +
                       std::to_string(v.dims[1]) + " x " + std::to_string(v.dims[2]) +
                       " samples, more than the 2^31 a dense volume may hold here");
  const openvdb::Vec3d lo = transform.indexToWorld(box.min());
  v.origin = {lo[0], lo[1], lo[2]};
  v.values.resize(v.num_samples());
  if (grid->isType<openvdb::FloatGrid>())
    copy_to_volume(*openvdb::gridConstPtrCast<openvdb::FloatGrid>(grid), box, v);
  else
    copy_to_volume(*openvdb::gridConstPtrCast<openvdb::DoubleGrid>(grid), box, v);
  validate_volume(v, false);
  return v;
}

void write_vdb(const std::string& path, const Volume& v, const std::string& grid_name) {
  validate_volume(v, false);
  if (grid_name.empty()) throw InvalidInput("write_vdb: the grid name must not be empty");
  for (const std::size_t d : v.dims)
    if (d > std::size_t(1) << 30)
      throw InvalidInput("write_vdb: " + std::to_string(d) + " samples on one axis are too many");
  initialize_openvdb();
  // Every sample becomes an active voxel (tolerance -1: none is pruned to
  // the background), so that reading the file back gives the same box.
  const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0),
                               openvdb::Coord(int(v.dims[0]) - 1, int(v.dims[1]) - 1, int(v.dims[2]) - 1));
  openvdb::tools::Dense<const float, openvdb::tools::LayoutXYZ> dense(box, v.values.data());
  const openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
  openvdb::tools::copyFromDense(dense, *grid, -1.0f);
  // Scale, then translate, applied to a unit transform: this keeps the
  // spacing and origin bit for bit. A transform made from a matrix is
  // simplified through an affine decomposition, which moved a spacing of
  // 0.05 by 6 units in the last place.
  const openvdb::math::Transform::Ptr transform = openvdb::math::Transform::createLinearTransform(1.0);
  transform->postScale(openvdb::Vec3d(v.spacing[0], v.spacing[1], v.spacing[2]));
  transform->postTranslate(openvdb::Vec3d(v.origin[0], v.origin[1], v.origin[2]));
  grid->setTransform(transform);
  grid->setName(grid_name);
  try {
    openvdb::io::File file(path);
    file.write({grid});
    file.close();
  } catch (const openvdb::Exception& e) {
    throw ParseError(path + ": cannot write: " + e.what());
  }
}

}  // namespace surfvol
