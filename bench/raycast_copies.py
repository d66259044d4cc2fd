"""bench_raycast's spline/trilinear ratios over several byte-identical copies of the binary.

On the project's VM (2026-12-22) the same executable bytes ran the spline caster up to 15 % slower
from one file than from a copy of it, and copies differed by a few per cent from each other,
persistently, while the trilinear caster did not change: where a file's pages sit in physical
memory moves the hot code against the hot data in the physically indexed caches. One binary can
therefore be a few per cent off either way; this runs each of N fresh copies (interleaved, so
that slow moments of the machine spread over all of them) and reports, per volume, the median
pair ratio of every copy and the median over the copies. With --against OTHER it makes as many
copies of a second build and runs the copies of the two alternately (A B A B ...), so that both
builds see the same moments of the machine; it reports both, and the first's medians minus the
second's.

    /usr/bin/python3 bench/raycast_copies.py BENCH_RAYCAST [--against OTHER] [--copies N] [--pairs P] [--rounds R]
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

ROW = re.compile(r"^\| (.+?) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| [0-9.]+-[0-9.]+ \|$")


def median_ratios(binary, pairs):
    """{volume: median pair ratio} from one bench_raycast run of the interleaved table."""
    out = subprocess.run([binary, "--runs", "1", "--pairs", str(pairs)], check=True, capture_output=True,
                         text=True).stdout
    table = out[out.index("Interleaved"):]
    ratios = {}
    for line in table.splitlines():
        m = ROW.match(line)
        if m:
            ratios[m.group(1)] = float(m.group(5))
    if not ratios:
        sys.exit(f"no interleaved table in the output of {binary}")
    return ratios


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary")
    parser.add_argument("--against", help="a second bench_raycast to compare with, run alternately")
    parser.add_argument("--copies", type=int, default=6)
    parser.add_argument("--pairs", type=int, default=11)
    parser.add_argument("--rounds", type=int, default=1, help="runs of each copy (their median is the copy's)")
    args = parser.parse_args()
    if args.copies < 1 or args.pairs < 1 or args.rounds < 1:
        sys.exit("--copies, --pairs and --rounds must be >= 1")
    binaries = [args.binary] + ([args.against] if args.against else [])
    if len(set(map(os.path.realpath, binaries))) < len(binaries):
        sys.exit("--against must name another binary")
    for binary in binaries:
        if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
            sys.exit(f"{binary}: not an executable file (build it: make bench, or the cmake lines in docs/volume.md)")
    with tempfile.TemporaryDirectory(prefix="raycast_copies_") as scratch:
        copies = {binary: [] for binary in binaries}
        for i in range(args.copies):
            for b, binary in enumerate(binaries):
                path = os.path.join(scratch, f"build{b}_copy{i}")
                shutil.copy2(binary, path)
                copies[binary].append(path)
        runs = {path: [] for paths in copies.values() for path in paths}
        for r in range(args.rounds):
            for i in range(args.copies):  # copy i of each build, then copy i + 1 of each
                for binary in binaries:
                    path = copies[binary][i]
                    runs[path].append(median_ratios(path, args.pairs))
                    print(f"round {r + 1}, {os.path.basename(path)}: done", file=sys.stderr, flush=True)
    medians = {}
    for binary in binaries:
        paths = copies[binary]
        volumes = list(runs[paths[0]][0])
        per_copy = {v: [statistics.median(run[v] for run in runs[path]) for path in paths] for v in volumes}
        medians[binary] = {v: statistics.median(per_copy[v]) for v in volumes}
        print(f"{binary}:\n")
        print(f"| volume | median over {args.copies} copies | least | largest | per copy |")
        print("|---|---:|---:|---:|---|")
        for v in volumes:
            values = per_copy[v]
            print(f"| {v} | {medians[binary][v]:.3f} | {min(values):.3f} | {max(values):.3f} | "
                  + " ".join(f"{x:.3f}" for x in values) + " |")
        print()
    if args.against:
        first, second = medians[args.binary], medians[args.against]
        print("| volume | median ratio, first minus second |")
        print("|---|---:|")
        for v in first:
            print(f"| {v} | {first[v] - second.get(v, float('nan')):+.3f} |")


if __name__ == "__main__":
    main()
