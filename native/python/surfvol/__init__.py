"""surfvol: surface and volume analysis (C++ core, see the project README).

All functions take and return numpy arrays; the work happens in the native
module ``_surfvol``. Errors: ``InvalidInput`` (a ``ValueError``) for bad
arguments, ``ParseError`` for unreadable files, ``Cancelled`` when a progress
callback returned False; all derive from ``surfvol.Error``.
"""
from ._surfvol import (  # noqa: F401
    Cancelled,
    CurvatureGlyphs,
    CurvatureResult,
    CurvatureTestMesh,
    Error,
    InvalidInput,
    ParseError,
    Polylines,
    TriangleSamples,
    __version__,
    cubic_fit_curvature,
    curvature,
    curvature_distance,
    curvature_errors,
    curvature_test_mesh,
    diverging_colors,
    evaluation_estimators,
    jet_fit_curvature,
    quadratic_fit_curvature,
    quadratic_taylor_curvature,
    read_mesh,
    run_evaluation_estimator,
    rusinkiewicz_curvature,
    symmetric_range,
    triangle_curvature,
    triangle_curvature_glyphs,
    vertex_curvature_glyphs,
    vertex_normals,
    vertex_normals_from_corners,
    write_ply,
)
