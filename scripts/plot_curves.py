#!/usr/bin/env python3
"""Learning curves of `bolt train` runs: greedy-evaluation return against training env steps.

usage: plot_curves.py OUT.png TITLE=DIR[,DIR…] …
Each DIR holds a curve.csv written by `bolt train`; the label of a line is the directory name.
Needs matplotlib (e.g. the peers' virtualenv, ~/.peers-venv); not part of bolt's build or tests.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def greedy_rows(path):
    with open(os.path.join(path, "curve.csv")) as f:
        for row in csv.DictReader(f):
            if row["kind"] != "train":
                yield int(row["env_steps"]), float(row["return"]), row["goal"] == "1"


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    out, panels = argv[0], [a.split("=", 1) for a in argv[1:]]
    cols = min(3, len(panels))
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.6 * rows), squeeze=False)
    for ax, (title, dirs) in zip(axes.flat, panels):
        for d in dirs.split(","):
            data = list(greedy_rows(d))
            if not data:
                continue
            xs = [max(x, 1) for x, _, _ in data]
            ax.plot(xs, [y for _, y, _ in data], label=os.path.basename(d.rstrip("/")))
            first = next((x for x, _, g in data if g), None)
            if first:
                ax.axvline(max(first, 1), linestyle=":", linewidth=0.8, color=ax.lines[-1].get_color())
        ax.set_xscale("log")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("training env steps")
        ax.set_ylabel("greedy return")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    fig.suptitle("bolt train: greedy evaluation return (dotted: first goal)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
