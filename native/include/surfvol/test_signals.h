// Synthetic volume test signals of the thesis (Section 8.6.1).
#pragma once
#include <span>
#include <vector>

#include "surfvol/volume.h"

namespace surfvol {

// The Marschner–Lobb benchmark (8.9) with α = 1/4, f_M = 6 on [-1, 1]³:
// (1 - sin(π z / 2) + α (1 + cos(2π f_M cos(π r / 2)))) / (2 (1 + α)),
// r = sqrt(x² + y²); values in [0, 1].
double marschner_lobb(const Vec3& p);
std::vector<double> marschner_lobb(std::span<const double> points);  // 3 per point

// n³ samples of it at the centres of n cubes per axis covering [-1, 1]³
// (spacing 2/n, origin -1 + 1/n), the sampling of Figure 8.1 (n = 41).
// Throws InvalidInput for n < 2.
Volume marschner_lobb_volume(int n);

}  // namespace surfvol
