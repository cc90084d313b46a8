#!/usr/bin/python3
"""Plots mcvolume-bench --scaling's CSV: one PNG per series (each pass's seconds against what
grows, both renderers, log-log: a colour per pass, solid the reference, dashed the GPU), and
scaling.md, a table with the growth exponent of each pass
(the slope of log time against log size between the series' first and last points).

    /usr/bin/python3 scripts/plot-scaling.py scaling.csv OUT_DIR
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"voxels": "voxels (CThead resampled over the same box)", "pixels": "pixels",
          "iterations": "iterations (preview preset each)", "surfaces": "isosurfaces"}
PASSES = ["first-hit", "beauty", "ao", "sss", "total"]


def main(argv):
    rows = list(csv.DictReader(open(argv[0])))
    out = argv[1]
    data = defaultdict(lambda: defaultdict(list))  # (series, renderer) -> pass -> [(x, t)]
    for r in rows:
        data[(r["series"], r["renderer"])][r["pass"]].append((float(r["value"]), float(r["seconds"])))
    lines = ["| series | renderer | " + " | ".join(PASSES) + " |",
             "|---|---|" + "---|" * len(PASSES)]
    for series in LABELS:
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for renderer, style in (("reference", "-"), ("gpu", "--")):
            passes = data.get((series, renderer))
            if not passes:
                continue
            exponents = []
            for colour, name in enumerate(PASSES):
                points = sorted(passes.get(name, []))
                if not points:
                    exponents.append("")
                    continue
                xs, ts = zip(*points)
                if min(ts) > 0:
                    ax.plot(xs, ts, style, marker="o", color="C%d" % colour,
                            label="%s %s" % (renderer, name))
                (x0, t0), (x1, t1) = points[0], points[-1]
                exponents.append("%.2f" % (math.log(t1 / t0) / math.log(x1 / x0))
                                 if t0 > 0 and t1 > 0 and x1 > x0 else "")
            lines.append("| %s | %s | %s |" % (series, renderer, " | ".join(exponents)))
        slab = data.get(("slab", "reference")), data.get(("slab", "gpu"))
        if series == "voxels":
            # The 1024 x 1024 x 8 slab beside the cubes: its fine in-plane spacing sets the step.
            for renderer, passes, marker in (("reference", slab[0], "s"), ("gpu", slab[1], "D")):
                if passes:
                    for (x, t) in passes["total"]:
                        ax.plot([x], [t], marker, color="black", markerfacecolor="none",
                                label="%s total, 1024x1024x8 slab" % renderer)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(LABELS[series])
        ax.set_ylabel("seconds")
        ax.set_title("cost against %s (CThead, Grace, preview)" % series)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "scaling-%s.png" % series), dpi=110)
        plt.close(fig)
    with open(os.path.join(out, "scaling.md"), "w") as f:
        f.write("Growth exponent of each pass's time between the series' first and last points "
                "(time ~ size^exponent; from scaling.csv).\n\n" + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1:])
