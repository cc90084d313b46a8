#!/usr/bin/env bash
# Regenerates Documentation/performance: one benchmark run's figures (bench.json, the README's
# table), the cost study (scaling.csv, its plots and table) and the GPU's bias against the
# reference on every scan, with the paper's march (gpu-bias.md) and with exact crossings
# (gpu-bias-exact.md), at 240 iterations, where 0.2 % can be told from the noise. About an hour on
# two cores (the reference's renders are kept in build/gpu-bias-cache for the second set); run
# from the repository root after a build, on a display or under Xvfb.
set -euo pipefail
out=Documentation/performance
data=${MCV_DATA_DIR:-../shared/data}
xvfb-run -a build/bin/mcvolume-bench "$data" --json $out/bench.json
xvfb-run -a build/bin/mcvolume-bench "$data" --scaling $out/scaling.csv
/usr/bin/python3 scripts/plot-scaling.py $out/scaling.csv $out
xvfb-run -a /usr/bin/python3 scripts/gpu-bias.py build "$data" $out/gpu-bias.md --spp 240 \
  --cache build/gpu-bias-cache
xvfb-run -a /usr/bin/python3 scripts/gpu-bias.py build "$data" $out/gpu-bias-exact.md --spp 240 \
  --cache build/gpu-bias-cache --gpu-args "--crossings exact"
