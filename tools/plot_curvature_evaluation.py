#!/usr/bin/python3
"""Plots of the curvature evaluation (thesis Figures 3.5, 3.6, 3.9, 3.10).

Reads the JSON of `surfvol eval curvature --json` and writes, for every
surface and triangulation, a PNG with distK, distH and distP against the
noise level s: one line per estimator, the thesis' five (NP, NE, CF, QF, QT)
drawn solid. With --table it prints the Markdown table of
docs/curvature-evaluation.md instead. No numbers are computed here beyond
picking them out of the JSON.

    build/host/native/surfvol eval curvature --json > bench/results/curvature_evaluation.json
    tools/plot_curvature_evaluation.py bench/results/curvature_evaluation.json --out docs/images
    tools/plot_curvature_evaluation.py bench/results/curvature_evaluation.json --table
"""
import argparse
import collections
import json
import pathlib
import sys

THESIS = ["NP", "NE", "CF", "QF", "QT"]
MEASURES = [("distK", "dist$_K$ (mean squared error of K)"),
            ("distH", "dist$_H$ (mean squared error of H)"),
            ("distP", "dist$_P$ (mean angle error, rad)")]
LABELS = {"grid": "1 (random diagonals)", "delaunay": "2 (perturbed Delaunay)"}


def load(path):
    with open(path) as f:
        data = json.load(f)
    if data.get("command") != "eval curvature":
        sys.exit(f"{path}: not the output of 'surfvol eval curvature --json'")
    # (surface, triangulation) -> estimator -> [(s, row), ...] in noise order
    cases = collections.OrderedDict()
    for row in data["results"]:
        key = (row["surface"], row["triangulation"])
        cases.setdefault(key, collections.OrderedDict()).setdefault(row["estimator"], []).append(row)
    return data, cases


def plot(data, cases, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    estimators = [e["name"] for e in data["estimators"]]
    colours = dict(zip(estimators, plt.get_cmap("tab20").colors))
    written = []
    for (surface, triangulation), by_estimator in cases.items():
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
        for ax, (measure, title) in zip(axes, MEASURES):
            for name, rows in by_estimator.items():
                thesis = name in THESIS
                ax.plot([r["noise"] for r in rows], [r[measure] for r in rows], marker="o", markersize=3,
                        color=colours[name], linewidth=2.2 if thesis else 1.2,
                        linestyle="-" if thesis else "--", label=name)
            ax.set_yscale("log")
            ax.set_xlabel("noise s (displacement up to s·d/100)")
            ax.set_title(title, fontsize=10)
            ax.grid(True, which="major", alpha=0.3)
        mesh = next(m for m in data["meshes"] if (m["surface"], m["triangulation"]) == (surface, triangulation))
        fig.suptitle(f"{surface} {LABELS.get(triangulation, triangulation)}: {mesh['triangles']} triangles, "
                     f"{data['protocol']['trials']} trials", fontsize=12)
        axes[2].legend(fontsize=8, ncol=2, loc="lower right")
        fig.tight_layout()
        path = out / f"curvature_eval_{surface}_{triangulation}.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        written.append(path)
    return written


def table(data, cases):
    lines = []
    for (surface, triangulation), by_estimator in cases.items():
        noise = [r["noise"] for r in next(iter(by_estimator.values()))]
        lines.append(f"\n#### {surface} {LABELS.get(triangulation, triangulation)}\n")
        lines.append("| estimator | " + " | ".join(f"s = {s:g}: K / H / P" for s in noise) + " |")
        lines.append("|---|" + "---:|" * len(noise))
        for name, rows in by_estimator.items():
            cells = [f"{r['distK']:.2e} / {r['distH']:.2e} / {r['distP']:.2e}" for r in rows]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("docs/images"))
    parser.add_argument("--table", action="store_true", help="print the Markdown table instead of plotting")
    args = parser.parse_args()
    data, cases = load(args.json)
    if args.table:
        print(table(data, cases))
        return
    for path in plot(data, cases, args.out):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
