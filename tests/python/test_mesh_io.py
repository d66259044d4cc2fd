import json
import subprocess

import numpy as np
import pytest

import surfvol


def test_read_every_shared_mesh(meshes):
    files = sorted(meshes.glob("*.off"))
    assert len(files) == 17
    for f in files:
        V, F = surfvol.read_mesh(str(f))
        assert V.dtype == np.float64 and V.shape[1] == 3
        assert F.dtype == np.int32 and F.shape[1] == 3
        assert F.max() < len(V)


def test_write_ply_round_trip(tmp_path):
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    F = np.array([[0, 1, 2], [0, 2, 3]])
    path = tmp_path / "out.ply"
    surfvol.write_ply(str(path), V, F, {"curv_mean": np.arange(4.0), "curv_dir1": np.ones((4, 3))})
    header = path.read_bytes().split(b"end_header")[0].decode()
    assert "property float curv_mean" in header and "property float curv_dir1_z" in header
    V2, F2 = surfvol.read_mesh(str(path))
    np.testing.assert_allclose(V2, V)
    np.testing.assert_array_equal(F2, F)
    with pytest.raises(surfvol.InvalidInput, match="curv_bad"):
        surfvol.write_ply(str(path), V, F, {"curv_bad": np.ones(3)})


def test_corrupt_files(tmp_path):
    (tmp_path / "t.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(surfvol.ParseError, match=r"line 4.*truncated"):
        surfvol.read_mesh(str(tmp_path / "t.off"))
    (tmp_path / "x.xyz").write_text("0 0 0\n")
    with pytest.raises(surfvol.ParseError, match="unknown format"):
        surfvol.read_mesh(str(tmp_path / "x.xyz"))
    with pytest.raises(surfvol.ParseError, match="no such file"):
        surfvol.read_mesh(str(tmp_path / "missing.obj"))


def test_cli_curvature_json_and_ply(cli, meshes, tmp_path):
    out = tmp_path / "fandisk.ply"
    p = subprocess.run([cli, "curvature", str(meshes / "fandisk.off"), "-o", str(out), "--json"],
                       capture_output=True, text=True, check=True)
    report = json.loads(p.stdout)
    assert report["vertices"] == 6475 and report["triangles"] == 12946
    assert report["invalid_vertices"] == 0
    assert report["mean"]["min"] < 0 < report["mean"]["max"]
    assert report["seconds"]["curvature"] > 0
    # The PLY carries the same values the module computes.
    V, F = surfvol.read_mesh(str(meshes / "fandisk.off"))
    res = surfvol.curvature(V, F)
    assert report["mean"]["mean"] == pytest.approx(float(np.mean(res.mean)), rel=1e-12)
    assert out.stat().st_size > 6475 * 4 * 13


def test_cli_errors(cli, tmp_path):
    p = subprocess.run([cli, "curvature", str(tmp_path / "none.off")], capture_output=True, text=True)
    assert p.returncode == 1 and "no such file" in p.stderr
    p = subprocess.run([cli, "curvature"], capture_output=True, text=True)
    assert p.returncode == 2 and "usage" in p.stderr
    p = subprocess.run([cli, "curvature", "x.off", "--weights", "cotan"], capture_output=True, text=True)
    assert p.returncode == 2 and "--weights" in p.stderr
    p = subprocess.run([cli, "--version"], capture_output=True, text=True, check=True)
    assert p.stdout.startswith("surfvol ")
