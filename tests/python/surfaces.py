"""Analytic test surfaces with exact normals and curvatures (numpy only)."""
import numpy as np


def grid_triangles(nu, nv, wrap_v):
    rows = nv if wrap_v else nv + 1
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="xy")
    a = j * nu + i
    b = j * nu + (i + 1) % nu
    c = ((j + 1) % rows) * nu + i
    d = ((j + 1) % rows) * nu + (i + 1) % nu
    tris = np.concatenate([np.stack([a, b, d], -1).reshape(-1, 3), np.stack([a, d, c], -1).reshape(-1, 3)])
    return tris.astype(np.int32)


def torus(R, r, nu, nv):
    u, v = np.meshgrid(2 * np.pi * np.arange(nu) / nu, 2 * np.pi * np.arange(nv) / nv, indexing="xy")
    u, v = u.ravel(), v.ravel()
    rho = R + r * np.cos(v)
    pts = np.stack([rho * np.cos(u), rho * np.sin(u), r * np.sin(v)], -1)
    nrm = np.stack([np.cos(v) * np.cos(u), np.cos(v) * np.sin(u), np.sin(v)], -1)
    K = np.cos(v) / (r * rho)
    H = 0.5 * (1 / r + np.cos(v) / rho)
    return pts, grid_triangles(nu, nv, True), nrm, K, H


def sphere(r, nu, nv, cap=0.15):
    u, v = np.meshgrid(2 * np.pi * np.arange(nu) / nu, cap + (np.pi - 2 * cap) * np.arange(nv + 1) / nv, indexing="xy")
    u, v = u.ravel(), v.ravel()
    nrm = np.stack([np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), -np.cos(v)], -1)
    return r * nrm, grid_triangles(nu, nv, False), nrm
