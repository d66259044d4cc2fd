// The native module _surfvol: one bind_<capability>() per capability.
#include "bind_common.h"

PYBIND11_MODULE(_surfvol, m) {
  m.doc() = "surfvol native core (C++): surface and volume analysis from the thesis";
  m.attr("__version__") = SURFVOL_VERSION;
  surfvol::bind::bind_errors(m);
  surfvol::bind::bind_mesh(m);
  surfvol::bind::bind_connectivity(m);
  surfvol::bind::bind_volume(m);
  surfvol::bind::bind_features(m);
  surfvol::bind::bind_curvature(m);  // defines CurvatureResult, which the next two return
  surfvol::bind::bind_curvature_estimators(m);
  surfvol::bind::bind_curvature_evaluation(m);
  surfvol::bind::bind_curvature_glyphs(m);
  surfvol::bind::bind_lineart(m);  // after bind_curvature: takes a CurvatureResult
}
