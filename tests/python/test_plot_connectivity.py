"""tools/plot_connectivity.py: merging bench_connectivity runs (best speed, equal bits)."""
import pathlib
import subprocess
import sys

TOOL = pathlib.Path(__file__).resolve().parents[2] / "tools" / "plot_connectivity.py"
HEADER = ("| mesh | V | T | splits | FIXED | HC | F&AC | tree first | context | best stream | Draco valence | "
          "meshopt codec | encode M tri/s | decode M tri/s | context enc / dec M tri/s | Draco enc / dec M tri/s |\n"
          "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n")


def run(name, context_bits, encode, decode, context, draco):
    return (f"Measured somewhere.\n\n{HEADER}| {name} | 4 | 4 | 0 | 3.5 | 2.5 | 2.0 | 1.9 | {context_bits} | 2.1 | 2.2 | 30.0 | "
            f"{encode} | {decode} | {context} | {draco} |\n\nBest payload <= Draco valence on 1 of 1 meshes.\n")


def merged(tmp_path, text):
    path = tmp_path / "runs.md"
    path.write_text(text)
    return subprocess.run([sys.executable, str(TOOL), str(path), "--table"], capture_output=True, text=True)


def test_every_speed_is_the_best_of_the_runs(tmp_path):
    out = merged(tmp_path, run("tet", "1.500", "9.0", "20.0", "7.0 / 14.0", "2.0 / 8.0") +
                 run("tet", "1.500", "11.0", "18.0", "6.0 / 16.5", "2.5 / 7.0"))
    assert out.returncode == 0, out.stderr
    row = [line for line in out.stdout.splitlines() if line.startswith("| tet |")]
    assert len(row) == 1
    cells = [c.strip() for c in row[0].strip("|").split("|")]
    assert cells[8] == "1.500"
    assert cells[12:] == ["11.0", "20.0", "7.0 / 16.5", "2.5 / 8.0"]
    assert "Best of 2 run(s)" in out.stdout


def test_runs_with_different_bits_are_refused(tmp_path):
    out = merged(tmp_path, run("tet", "1.500", "9.0", "20.0", "7.0 / 14.0", "2.0 / 8.0") +
                 run("tet", "1.600", "9.0", "20.0", "7.0 / 14.0", "2.0 / 8.0"))
    assert out.returncode != 0
    assert "context differs between runs" in out.stderr


def test_a_file_without_a_table_is_refused(tmp_path):
    out = merged(tmp_path, "no table here\n")
    assert out.returncode != 0
    assert "no bench_connectivity table" in out.stderr
