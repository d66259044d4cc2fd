// The ghost layer of cube-centred reconstructions (VolumeBoundary, volume.h).
#include "volume/cube_centred_samples.h"

#include <algorithm>
#include <limits>
#include <string>

#include "surfvol/errors.h"

namespace surfvol::detail {

const char* boundary_name(VolumeBoundary b) {
  switch (b) {
    case VolumeBoundary::Interior: return "interior";
    case VolumeBoundary::Clamp: return "clamp";
    case VolumeBoundary::Linear: return "linear";
  }
  return "?";
}

CubeCentredSamples cube_centred_samples(const Volume& volume, VolumeBoundary boundary, const char* model) {
  validate_volume(volume, true);
  const std::size_t min_samples = boundary == VolumeBoundary::Interior ? 3 : boundary == VolumeBoundary::Linear ? 2 : 1;
  for (int a = 0; a < 3; ++a) {
    if (volume.dims[a] < min_samples)
      throw InvalidInput(std::string(model) + " with boundary '" + boundary_name(boundary) + "' needs at least " +
                         std::to_string(min_samples) + " samples per axis, axis " + std::to_string(a) + " has " +
                         std::to_string(volume.dims[a]));
    if (volume.dims[a] > std::size_t(std::numeric_limits<int>::max() / 2))
      throw InvalidInput("volume axis " + std::to_string(a) + " is too long");
  }
  CubeCentredSamples out;
  if (boundary == VolumeBoundary::Interior) {
    // Cubes of the inner samples; the grid itself holds every stencil.
    out.dims = volume.dims;
    out.data = volume.values;
    for (int a = 0; a < 3; ++a) {
      out.cubes[a] = int(volume.dims[a]) - 2;
      out.first_centre[a] = volume.origin[a] + volume.spacing[a];
    }
    return out;
  }
  for (int a = 0; a < 3; ++a) {
    out.cubes[a] = int(volume.dims[a]);
    out.dims[a] = volume.dims[a] + 2;
    out.first_centre[a] = volume.origin[a];
  }
  out.data.assign(out.dims[0] * out.dims[1] * out.dims[2], 0.0f);
  const std::size_t D0 = out.dims[0], D1 = out.dims[1];
  auto at = [&](std::size_t x, std::size_t y, std::size_t z) -> float& { return out.data[x + D0 * (y + D1 * z)]; };
  for (std::size_t z = 0; z < volume.dims[2]; ++z)
    for (std::size_t y = 0; y < volume.dims[1]; ++y)
      for (std::size_t x = 0; x < volume.dims[0]; ++x) at(x + 1, y + 1, z + 1) = volume.at(x, y, z);
  // Ghost layer, axis by axis, so that edges and corners of the layer are
  // extrapolated from already extended values (x first, then y, then z).
  const bool linear = boundary == VolumeBoundary::Linear;
  auto ghost = [&](float border, float inner) { return linear ? 2.0f * border - inner : border; };
  const std::size_t n0 = volume.dims[0], n1 = volume.dims[1], n2 = volume.dims[2];
  for (std::size_t z = 1; z <= n2; ++z)
    for (std::size_t y = 1; y <= n1; ++y) {
      at(0, y, z) = ghost(at(1, y, z), at(std::min<std::size_t>(2, n0), y, z));
      at(n0 + 1, y, z) = ghost(at(n0, y, z), at(n0 > 1 ? n0 - 1 : 1, y, z));
    }
  for (std::size_t z = 1; z <= n2; ++z)
    for (std::size_t x = 0; x < D0; ++x) {
      at(x, 0, z) = ghost(at(x, 1, z), at(x, std::min<std::size_t>(2, n1), z));
      at(x, n1 + 1, z) = ghost(at(x, n1, z), at(x, n1 > 1 ? n1 - 1 : 1, z));
    }
  for (std::size_t y = 0; y < D1; ++y)
    for (std::size_t x = 0; x < D0; ++x) {
      at(x, y, 0) = ghost(at(x, y, 1), at(x, y, std::min<std::size_t>(2, n2)));
      at(x, y, n2 + 1) = ghost(at(x, y, n2), at(x, y, n2 > 1 ? n2 - 1 : 1));
    }
  return out;
}

}  // namespace surfvol::detail
