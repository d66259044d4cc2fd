import json
import subprocess


def features(cli, *args):
    p = subprocess.run([cli, "features", *map(str, args), "--json"], capture_output=True, text=True, check=True)
    return json.loads(p.stdout)


def test_cli_features_json_uses_the_crease_pipeline(cli, meshes, tmp_path):
    out = tmp_path / "fandisk_features.ply"
    report = features(cli, meshes / "fandisk.off", "-o", out)
    assert report["pipeline"] == "crease"
    assert report["vertices"] == 6475 and report["triangles"] == 12946
    assert report["refinement_levels"] == 3 and report["refined_vertices"] > 64 * report["vertices"] * 0.9
    assert 0 < report["line_vertices"] <= report["region_vertices"] < report["vertices"]
    assert report["nodes"] > 0 and report["arcs"] > 20 and report["patches"] > 8
    assert report["feature_edges"] >= report["line_vertices"] - report["arcs"]
    assert set(report["seconds"]) == {"read", "features"}
    assert b"feature_strength" in out.read_bytes()[:1000]
    # The same numbers as the Python binding (both call feature_lines_from_curvature with crease_options()).
    import surfvol
    V, F = surfvol.read_mesh(str(meshes / "fandisk.off"))
    r = surfvol.feature_lines_from_curvature(V, F)
    assert report["line_vertices"] == int(r["lines"].sum()) and report["feature_edges"] == len(r["edges"])
    assert report["arcs"] == len(r["arcs"]) and report["patches"] == r["num_patches"]


def test_cli_features_options(cli, meshes):
    unrefined = features(cli, meshes / "fandisk.off", "--refine", "0")
    assert unrefined["refinement_levels"] == 0 and unrefined["refined_vertices"] == unrefined["vertices"]
    sharp = features(cli, meshes / "fandisk.off", "--threshold", "100")
    default = features(cli, meshes / "fandisk.off")
    assert sharp["feature_edges"] < default["feature_edges"]


def test_cli_features_percentile_pipeline(cli, meshes, tmp_path):
    out = tmp_path / "fandisk_features.ply"
    report = features(cli, meshes / "fandisk.off", "--pipeline", "percentile", "-o", out)
    assert report["pipeline"] == "percentile" and report["refinement_levels"] == 0
    assert 0 < report["line_vertices"] < report["region_vertices"] < report["vertices"]
    assert report["nodes"] > 0 and report["arcs"] > 0 and report["patches"] > 1
    assert set(report["seconds"]) == {"read", "curvature", "features"}
    assert b"curv_max_abs" in out.read_bytes()[:1000]


def test_cli_features_text_output(cli, meshes):
    p = subprocess.run([cli, "features", str(meshes / "fandisk.off")], capture_output=True, text=True, check=True)
    assert "feature edges" in p.stdout and "(crease pipeline)" in p.stdout


def test_cli_features_usage_errors(cli, meshes):
    p = subprocess.run([cli, "features", str(meshes / "fandisk.off"), "--prune", "-1"], capture_output=True, text=True)
    assert p.returncode == 2 and "--prune" in p.stderr
    p = subprocess.run([cli, "features", str(meshes / "fandisk.off"), "--bogus"], capture_output=True, text=True)
    assert p.returncode == 2 and "unknown option '--bogus'" in p.stderr
    p = subprocess.run([cli, "features", str(meshes / "fandisk.off"), "--pipeline", "magic"], capture_output=True,
                       text=True)
    assert p.returncode == 2 and "--pipeline" in p.stderr
    p = subprocess.run([cli, "features", str(meshes / "fandisk.off"), "--pipeline", "percentile", "--refine", "2"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "--refine" in p.stderr
