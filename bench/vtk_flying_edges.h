// The VTK side of bench_flying_edges: VTK 9.1's headers do not compile as
// C++20 (vtkSMPTools.h), so vtk_flying_edges.cpp is built as C++17 and this
// interface uses plain types only.
#pragma once
#include <array>
#include <cstddef>
#include <memory>
#include <string>

struct FlyingEdgesRun {
  std::size_t triangles = 0, vertices = 0;
};

class FlyingEdges {
 public:
  // The dims[0] dims[1] dims[2] samples (x fastest) as a vtkImageData, made once.
  FlyingEdges(const std::array<std::size_t, 3>& dims, const std::array<double, 3>& spacing,
              const std::array<double, 3>& origin, const float* values);
  ~FlyingEdges();
  // vtkFlyingEdges3D::Update() with normals on `threads` SMP threads.
  FlyingEdgesRun run(double iso, int threads);
  static std::string backend();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
