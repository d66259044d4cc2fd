"""surfvol: surface and volume analysis (C++ core, see the project README).

All functions take and return numpy arrays; the work happens in the native
module ``_surfvol``. Errors: ``InvalidInput`` (a ``ValueError``) for bad
arguments, ``ParseError`` for unreadable files, ``Cancelled`` when a progress
callback returned False; all derive from ``surfvol.Error``.
"""
from ._surfvol import (  # noqa: F401
    Cancelled,
    CurvatureResult,
    EncodedConnectivity,
    Error,
    FreudenthalQuadratic,
    InvalidInput,
    IsosurfaceResult,
    LinearType6,
    ParseError,
    RaycastResult,
    Raycaster,
    Stripification,
    SuperSpline,
    TriangleSamples,
    Trilinear,
    TrilinearRaycaster,
    TriquadraticBSpline,
    Volume,
    curvature,
    decode_connectivity,
    diverging_colors,
    encode_connectivity,
    feature_lines,
    feature_lines_from_region,
    isosurface,
    read_mesh,
    read_raw,
    read_svc,
    read_volume,
    stripify,
    super_spline,
    symmetric_range,
    triangle_curvature,
    vertex_normals,
    vertex_normals_from_corners,
    write_nrrd,
    write_ply,
    write_svc,
    __version__,
)
