#!/usr/bin/env bash
# Regenerates Documentation/performance: one benchmark run's figures (bench.json, the README's
# table), the cost study (scaling.csv, its plots and table) and the GPU's bias against the
# reference on every scan (gpu-bias.md). About ten minutes on two cores; run from the repository
# root after a build, on a display or under Xvfb.
set -euo pipefail
out=Documentation/performance
data=${MCV_DATA_DIR:-../shared/data}
xvfb-run -a build/bin/mcvolume-bench "$data" --json $out/bench.json
xvfb-run -a build/bin/mcvolume-bench "$data" --scaling $out/scaling.csv
/usr/bin/python3 scripts/plot-scaling.py $out/scaling.csv $out
xvfb-run -a /usr/bin/python3 scripts/gpu-bias.py build "$data" $out/gpu-bias.md
