// The VTK side of bench_flying_edges (see vtk_flying_edges.h).
#include "vtk_flying_edges.h"

#include <algorithm>

#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>

struct FlyingEdges::Impl {
  vtkNew<vtkImageData> image;
  vtkNew<vtkFlyingEdges3D> filter;
};

FlyingEdges::FlyingEdges(const std::array<std::size_t, 3>& dims, const std::array<double, 3>& spacing,
                         const std::array<double, 3>& origin, const float* values)
    : impl_(new Impl) {
  const std::size_t count = dims[0] * dims[1] * dims[2];
  vtkNew<vtkFloatArray> scalars;
  scalars->SetNumberOfComponents(1);
  scalars->SetNumberOfTuples(vtkIdType(count));
  std::copy(values, values + count, scalars->GetPointer(0));
  impl_->image->SetDimensions(int(dims[0]), int(dims[1]), int(dims[2]));
  impl_->image->SetSpacing(spacing[0], spacing[1], spacing[2]);
  impl_->image->SetOrigin(origin[0], origin[1], origin[2]);
  impl_->image->GetPointData()->SetScalars(scalars);
  impl_->filter->SetInputData(impl_->image);
  impl_->filter->ComputeNormalsOn();
  impl_->filter->ComputeScalarsOff();
}

FlyingEdges::~FlyingEdges() = default;

FlyingEdgesRun FlyingEdges::run(double iso, int threads) {
  vtkSMPTools::Initialize(threads);
  impl_->filter->SetValue(0, iso);
  impl_->filter->Modified();
  impl_->filter->Update();
  vtkPolyData* out = impl_->filter->GetOutput();
  return {std::size_t(out->GetNumberOfPolys()), std::size_t(out->GetNumberOfPoints())};
}

std::string FlyingEdges::backend() { return vtkSMPTools::GetBackend(); }
