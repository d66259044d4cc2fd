"""surfvol: surface and volume analysis (C++ core, see the project README).

All functions take and return numpy arrays; the work happens in the native
module ``_surfvol``. Errors: ``InvalidInput`` (a ``ValueError``) for bad
arguments, ``ParseError`` for unreadable files, ``Cancelled`` when a progress
callback returned False; all derive from ``surfvol.Error``.
"""
from ._surfvol import (  # noqa: F401
    Cancelled,
    CurvatureResult,
    Error,
    InvalidInput,
    ParseError,
    TriangleSamples,
    __version__,
    curvature,
    diverging_colors,
    feature_lines,
    feature_lines_from_region,
    read_mesh,
    symmetric_range,
    triangle_curvature,
    vertex_normals,
    vertex_normals_from_corners,
    write_ply,
)
