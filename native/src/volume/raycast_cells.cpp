// What the ray casters of the comparison models share (CellRaycaster in
// surfvol/raycast.h): the min-max structure of the cells' samples, the
// whole-grid cast, and the render over the box of the cells that may hold iso.
// Each model's cast_in is in its own file (raycast_trilinear.cpp,
// raycast_linear_type6.cpp, raycast_freudenthal.cpp, which also has the
// Freudenthal model's own min-max structure).
#include <cmath>

#include "surfvol/errors.h"
#include "surfvol/raycast.h"
#include "volume/ray_traversal.h"

namespace surfvol {

template <class Model>
CellRaycaster<Model>::CellRaycaster(const Model& model, int threads)
    : model_(model), ranges_(detail::corner_range_bricks(model, threads)) {}

template <class Model>
RayHit CellRaycaster<Model>::cast(const Vec3& origin, const Vec3& direction, double iso, bool skip,
                                  double t_max) const {
  if (!std::isfinite(iso)) throw InvalidInput("iso-value must be finite");  // render_image checks it for render
  return cast_in(origin, direction, iso, skip, t_max, detail::whole_grid(ranges_.cells));
}

template <class Model>
RaycastImage CellRaycaster<Model>::render(const RaycastOptions& o) const {
  RaycastImage img;
  render(o, img);
  return img;
}

template <class Model>
void CellRaycaster<Model>::render(const RaycastOptions& o, RaycastImage& out) const {
  detail::render_in_active_box(ranges_, o, [&](auto&&... args) { return cast_in(args...); }, out);
}

template class CellRaycaster<Trilinear>;
template class CellRaycaster<LinearType6>;
template class CellRaycaster<FreudenthalQuadratic>;

}  // namespace surfvol
