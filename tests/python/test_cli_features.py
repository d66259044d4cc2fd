import json
import subprocess


def test_cli_features_json(cli, meshes, tmp_path):
    out = tmp_path / "fandisk_features.ply"
    p = subprocess.run([cli, "features", str(meshes / "fandisk.off"), "--json", "-o", str(out)],
                       capture_output=True, text=True, check=True)
    report = json.loads(p.stdout)
    assert report["vertices"] == 6475
    assert 0 < report["line_vertices"] < report["region_vertices"] < report["vertices"]
    assert report["nodes"] > 0 and report["arcs"] > 0 and report["patches"] > 1
    assert out.exists()


def test_cli_features_usage_errors(cli, meshes):
    p = subprocess.run([cli, "features", str(meshes / "fandisk.off"), "--prune", "-1"], capture_output=True, text=True)
    assert p.returncode == 2 and "--prune" in p.stderr
    p = subprocess.run([cli, "features", str(meshes / "fandisk.off"), "--bogus"], capture_output=True, text=True)
    assert p.returncode == 2 and "unknown option '--bogus'" in p.stderr
