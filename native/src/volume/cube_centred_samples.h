// Internal: the samples of a cube-centred reconstruction (super spline,
// triquadratic B-spline) with the ghost layer of its VolumeBoundary mode.
#pragma once
#include <array>
#include <vector>

#include "surfvol/huge_page_allocator.h"
#include "surfvol/volume.h"

namespace surfvol::detail {

struct CubeCentredSamples {
  std::array<int, 3> cubes{};          // cubes per axis
  std::array<std::size_t, 3> dims{};   // of data: cubes + 2 per axis
  HugePageVector<float> data;          // cube c is centred at data index c + 1
  Vec3 first_centre{};                 // world position of the centre of cube (0, 0, 0)
};

// Validates the volume (finite samples) and its size for the mode; `model`
// names the reconstruction in errors.
CubeCentredSamples cube_centred_samples(const Volume& volume, VolumeBoundary boundary, const char* model);

const char* boundary_name(VolumeBoundary boundary);

}  // namespace surfvol::detail
