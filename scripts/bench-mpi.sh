#!/usr/bin/env bash
# Rendering over MPI on this machine, measured (Documentation/Distributed.md): CThead at
# 512 x 512 under Grace, the preview preset, a fixed number of iterations, for each renderer
# 1 process x 2 threads against mpirun -np 2 x 1 thread split by samples and by tiles (the peer:
# the same cores used by threads), with the bytes every merge sends, its seconds and each
# process's peak memory (GNU time), from the renders' reports; and the cost model's inputs for a
# cluster. Usage: scripts/bench-mpi.sh [ITERATIONS] (from the root,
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
peak=(/usr/bin/time -a -f "%M") # each process's peak resident kilobytes, appended to a file
for renderer in "${renderers[@]}"; do
  # llvmpipe's rasteriser threads are the GPU's "cores": 2 in one process, 1 in each of two.
  LP_NUM_THREADS=2 "${peak[@]}" -o "$work/$renderer-threads.rss" "$render" --renderer "$renderer" \
    "${common[@]}" --threads 2 --output "$work/threads.exr" --report "$work/$renderer-threads.json"
  for split in samples tiles; do
    LP_NUM_THREADS=1 $mpirun -np 2 -x LP_NUM_THREADS "${peak[@]}" -o "$work/$renderer-$split.rss" \
      "$render" --renderer "$renderer" "${common[@]}" --threads 1 --mpi-split "$split" \
      --output "$work/$split.exr" --report "$work/$renderer-$split.json"
  done
done
/usr/bin/python3 - "$work" "$iterations" "${renderers[@]}" <<'PY'
import json, sys
work, iterations, renderers = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
def peak_mb(name):
    return max(int(line) for line in open("%s/%s.rss" % (work, name)) if line.strip()) / 1024.0
print("CThead 512x512, preview, %d iterations; seconds of the whole render, the largest "
      "process's peak memory" % iterations)
print("%-10s %-22s %9s %8s %10s %14s %9s  %s" % ("renderer", "processes", "seconds", "ratio",
      "peak MB", "bytes/merge", "merge s", "samples per rank"))
for r in renderers:
    a = json.load(open("%s/%s-threads.json" % (work, r)))
    print("%-10s %-22s %9.2f %8s %10.0f %14s %9s" % (r, "1 rank x 2 threads", a["seconds"], "1.00",
          peak_mb(r + "-threads"), "-", "-"))
    for split in ("samples", "tiles"):
        b = json.load(open("%s/%s-%s.json" % (work, r, split)))
        m = b["mpi"]
        print("%-10s %-22s %9.2f %8.2f %10.0f %14.0f %9.3f  %s" % (r, "2 ranks x 1, " + split,
              b["seconds"], b["seconds"] / a["seconds"], peak_mb(r + "-" + split),
              m["bytes_per_merge"], m["merge_seconds"], m["samples_per_rank"]))
    b = json.load(open("%s/%s-samples.json" % (work, r)))
    m = b["mpi"]
    pixels = b["image"]["width"] * b["image"]["height"]
    print("  %s by samples: %.1f bytes per pixel per merge, merge throughput %.0f MB/s here, "
          "%.3f s per iteration on one rank x 2 threads"
          % (r, m["bytes_per_merge"] / pixels, m["bytes_per_merge"] / max(m["merge_seconds"], 1e-9) / 1e6,
             a["seconds"] / iterations))
PY
