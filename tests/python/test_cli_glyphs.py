"""`surfvol glyphs`: the curvature glyphs of the Blender operator, headless, as OBJ lines."""
import json
import subprocess

import numpy as np
import surfvol

KINDS = {"K+": "gauss_positive", "K-": "gauss_negative", "H+": "mean_positive", "H-": "mean_negative",
         "t1": "dir1", "t2": "dir2"}


def read_obj_lines(path):
    """{object name: (points (p, 3), [index lists, 0-based within the object])} of an OBJ of line elements."""
    objects, name, points, offset = {}, None, [], 0
    for line in path.read_text().splitlines():
        word, *rest = line.split()
        if word == "o":
            name = rest[0]
            offset = len(points)
            objects[name] = (offset, [])
        elif word == "v":
            points.append([float(x) for x in rest])
        elif word == "l":
            objects[name][1].append([int(i) - 1 - objects[name][0] for i in rest])
    points = np.array(points)
    bounds = sorted(start for start, _ in objects.values()) + [len(points)]
    ends = {start: bounds[bounds.index(start) + 1] for start, _ in objects.values()}
    return {n: (points[start:ends[start]], lines) for n, (start, lines) in objects.items()}


def test_cli_glyphs_match_the_module(cli, meshes, tmp_path):
    path = meshes / "fandisk.off"
    out = tmp_path / "glyphs.obj"
    p = subprocess.run([cli, "glyphs", str(path), "-o", str(out), "--json", "--subdivisions", "2",
                        "--scale-directions", "0.01"], capture_output=True, text=True, check=True)
    report = json.loads(p.stdout)
    V, F = surfvol.read_mesh(str(path))
    expected = surfvol.triangle_curvature_glyphs(V, F, subdivisions=2, scale_directions=0.01)
    assert report["scale_directions"] == 0.01
    assert report["scale_gauss"] == expected.scale_gauss
    objects = read_obj_lines(out)
    assert set(objects) == set(KINDS)
    for name, attribute in KINDS.items():
        lines = getattr(expected, attribute)
        assert report["glyphs"][name] == {"polylines": len(lines), "points": len(lines.points)}
        points, elements = objects[name]
        np.testing.assert_allclose(points, lines.points, rtol=1e-8, atol=1e-12)
        drawn = [list(range(a, b)) for a, b in zip(lines.offsets[:-1], lines.offsets[1:]) if b - a >= 2]
        assert elements == drawn
    # Every triangle of the fandisk gives exactly one t1 segment at its centroid.
    assert report["glyphs"]["t1"]["polylines"] == len(F)


def test_cli_glyphs_per_vertex_and_switches(cli, meshes):
    p = subprocess.run([cli, "glyphs", str(meshes / "fandisk.off"), "--setting", "vertices", "--no-gauss",
                        "--no-mean", "--json"], capture_output=True, text=True, check=True)
    report = json.loads(p.stdout)
    assert report["output"] is None and report["setting"] == "vertices"
    assert report["glyphs"]["K+"]["polylines"] == report["glyphs"]["H-"]["polylines"] == 0
    assert report["glyphs"]["t1"]["polylines"] == report["vertices"] == 6475


def test_cli_glyphs_errors(cli, meshes, tmp_path):
    p = subprocess.run([cli, "glyphs", str(meshes / "fandisk.off"), "--subdivisions", "0"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "--subdivisions" in p.stderr
    p = subprocess.run([cli, "glyphs", str(meshes / "fandisk.off"), "--subdivisions", "65"],
                       capture_output=True, text=True)
    assert p.returncode == 1 and "subdivisions" in p.stderr
    p = subprocess.run([cli, "glyphs", str(tmp_path / "missing.off")], capture_output=True, text=True)
    assert p.returncode == 1 and "missing.off" in p.stderr
    p = subprocess.run([cli, "glyphs", str(meshes / "fandisk.off"), "-o", str(tmp_path / "no" / "dir.obj")],
                       capture_output=True, text=True)
    assert p.returncode == 1 and "cannot write" in p.stderr
