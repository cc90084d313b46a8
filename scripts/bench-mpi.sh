#!/usr/bin/env bash
# Sample-parallel rendering on this machine, measured (Documentation/Distributed.md): CThead at
# 512 x 512 under Grace, the preview preset, a fixed number of iterations, for each renderer
# 1 process x 2 threads against mpirun -np 2 x 1 thread (the peer: the same cores used by
# threads), with the bytes every merge sends and its seconds, from the renders' reports; and the
# cost model's inputs for a cluster. Usage: scripts/bench-mpi.sh [ITERATIONS] (from the root,
# after the build; the GPU half under a display: xvfb-run -a scripts/bench-mpi.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
iterations=${1:-4}
render=$PWD/build/bin/mcvolume-render
scene=$PWD/Examples/Scenes/cthead-grace.json
mpirun="mpirun --oversubscribe --allow-run-as-root"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(--scene "$scene" --spp "$iterations" --adaptive off --denoise off --quiet --png none)

renderers=(reference)
[ -n "${DISPLAY:-}" ] && renderers+=(gpu)
for renderer in "${renderers[@]}"; do
  # llvmpipe's rasteriser threads are the GPU's "cores": 2 in one process, 1 in each of two.
  LP_NUM_THREADS=2 "$render" --renderer "$renderer" "${common[@]}" --threads 2 \
    --output "$work/threads.exr" --report "$work/$renderer-threads.json"
  LP_NUM_THREADS=1 $mpirun -np 2 -x LP_NUM_THREADS "$render" --renderer "$renderer" "${common[@]}" \
    --threads 1 --output "$work/ranks.exr" --report "$work/$renderer-ranks.json"
done
/usr/bin/python3 - "$work" "$iterations" "${renderers[@]}" <<'PY'
import json, sys
work, iterations, renderers = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
print("CThead 512x512, preview, %d iterations; seconds of the whole render" % iterations)
print("%-10s %16s %16s %8s %14s %10s" % ("renderer", "1 rank x 2 thr", "2 ranks x 1 thr",
                                         "ratio", "bytes/merge", "merge s"))
for r in renderers:
    a = json.load(open("%s/%s-threads.json" % (work, r)))
    b = json.load(open("%s/%s-ranks.json" % (work, r)))
    m = b["mpi"]
    print("%-10s %16.2f %16.2f %8.2f %14.0f %10.3f" % (r, a["seconds"], b["seconds"],
          b["seconds"] / a["seconds"], m["bytes_per_merge"], m["merge_seconds"]))
    pixels = b["image"]["width"] * b["image"]["height"]
    print("  %s: %.1f bytes per pixel per merge, merge throughput %.0f MB/s here, "
          "samples per rank %s, %.3f s per iteration on one rank x 2 threads"
          % (r, m["bytes_per_merge"] / pixels, m["bytes_per_merge"] / max(m["merge_seconds"], 1e-9) / 1e6,
             m["samples_per_rank"], a["seconds"] / iterations))
PY
