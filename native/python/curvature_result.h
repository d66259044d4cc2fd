// The Python form of surfvol::CurvatureResult, shared by the curvature
// bindings (normal-based estimator, the other estimators, the evaluation).
#pragma once
#include "bind_common.h"
#include "surfvol/curvature.h"

namespace surfvol::bind {

struct PyCurvatureResult {
  py::array k1, k2, mean, gauss, dir1, dir2, normals, valid;
  std::size_t degenerate_corners = 0, invalid_vertices = 0, reduced_fits = 0;
};

// Moves the arrays into numpy without copying.
PyCurvatureResult to_python(CurvatureResult&& r);

// A copy of the arrays of a PyCurvatureResult (e.g. to measure its errors);
// throws InvalidInput naming the array if a shape does not fit.
CurvatureResult from_python(const PyCurvatureResult& r);

}  // namespace surfvol::bind
