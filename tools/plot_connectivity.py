#!/usr/bin/python3
"""The connectivity benchmark as a picture and as one table (docs/connectivity.md).

Reads the raw output of one or more `bench_connectivity` runs (the Markdown
tables they print, kept in bench/results/connectivity.md) and draws, per
shared mesh, the payload bits per vertex of F&AC, the context-modelled coder
and Draco's valence coder, and the decoding speed of the same three beside
the 15 M triangles/s target. With several runs every speed is the best of
the runs (this virtual machine has slow phases of seconds to minutes, so a
run's best of 25 can fall entirely into one); the bits are the same in
every run, and a run whose bits differ is an error. --table prints the
merged table. Nothing is computed here beyond picking the numbers out.

    tools/plot_connectivity.py bench/results/connectivity.md --out docs/images/connectivity_bench.png
    tools/plot_connectivity.py bench/results/connectivity.md --table
"""
import argparse
import sys


SPEEDS = ("encode M tri/s", "decode M tri/s", "context enc / dec M tri/s", "Draco enc / dec M tri/s")


def main_tables(path):
    """Header and rows of every table whose header starts with | mesh | V | T |."""
    tables, header, rows = [], None, []
    with open(path) as f:
        for line in f:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if cells[:3] == ["mesh", "V", "T"]:
                header, rows = cells, []
                tables.append((header, rows))
            elif header is not None and line.startswith("|") and not set(cells[0]) <= set("-:"):
                rows.append(dict(zip(header, cells)))
            elif not line.startswith("|"):
                header = None
    if not tables or not tables[0][1]:
        sys.exit(f"{path}: no bench_connectivity table (a header '| mesh | V | T | ...')")
    return tables


def best_of_runs(tables):
    """One table: the bits of the first run (checked equal in the others), every speed the best of the runs."""
    header, first = tables[0]
    merged = [dict(row) for row in first]
    for _, rows in tables[1:]:
        if [r["mesh"] for r in rows] != [r["mesh"] for r in first]:
            sys.exit("the runs measured different meshes")
        for best, row in zip(merged, rows):
            for key in header:
                if key in SPEEDS:
                    parts = [max(float(a), float(b)) for a, b in zip(best[key].split("/"), row[key].split("/"))]
                    best[key] = " / ".join(f"{p:.1f}" for p in parts)
                elif key != "mesh" and best[key] != row[key]:
                    sys.exit(f"{row['mesh']}: {key} differs between runs ({best[key]} against {row[key]})")
    return header, merged


def pair(cell):
    """'9.3 / 14.3' -> (9.3, 14.3)."""
    first, second = cell.split("/")
    return float(first), float(second)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("table", help="bench_connectivity output (Markdown)")
    parser.add_argument("--out", help="PNG to write")
    parser.add_argument("--table", dest="print_table", action="store_true", help="print the merged table")
    args = parser.parse_args()
    tables = main_tables(args.table)
    header, rows = best_of_runs(tables)
    if args.print_table:
        print(f"Best of {len(tables)} run(s) per speed.\n")
        print("| " + " | ".join(header) + " |")
        print("|---|" + "---:|" * (len(header) - 1))
        for row in rows:
            print("| " + " | ".join(row[key] for key in header) + " |")
    if not args.out:
        return
    import matplotlib  # only for the picture: --table works without it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = [r["mesh"] for r in rows]
    x = range(len(rows))
    width = 0.27
    series = [
        ("F&AC", [float(r["F&AC"]) for r in rows], [float(r["decode M tri/s"]) for r in rows], "#999999"),
        ("context-modelled", [float(r["context"]) for r in rows],
         [pair(r["context enc / dec M tri/s"])[1] for r in rows], "#1f77b4"),
        ("Draco 1.5.5 valence", [float(r["Draco valence"]) for r in rows],
         [pair(r["Draco enc / dec M tri/s"])[1] for r in rows], "#d62728"),
    ]
    fig, (bits, speed) = plt.subplots(2, 1, figsize=(10, 6.4), sharex=True)
    for k, (label, bpv, decode, colour) in enumerate(series):
        offset = [i + (k - 1) * width for i in x]
        bits.bar(offset, bpv, width, label=label, color=colour)
        speed.bar(offset, decode, width, label=label, color=colour)
    bits.set_ylabel("bits per vertex\n(Draco: its connectivity)")
    bits.legend(loc="upper right", ncol=3, fontsize=8)
    speed.axhline(15, color="black", linewidth=0.8, linestyle="--")
    speed.text(-0.6, 15.6, "target 15 M", ha="left", fontsize=8)
    speed.set_ylabel("decode, M triangles/s")
    speed.set_xticks(list(x))
    speed.set_xticklabels(names, rotation=35, ha="right", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)


if __name__ == "__main__":
    main()
