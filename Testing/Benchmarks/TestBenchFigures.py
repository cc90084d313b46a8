#!/usr/bin/python3
"""The benchmark runs and writes its figures: mcvolume-bench at 64 x 64 with one repetition on
CThead writes every figure the README's table reads (Documentation/Performance.md), each finite
and positive (interactive frames' scale within [1, 8]), the fractions of the coherent fetch-rate limit (also with every pixel drawing the same
random numbers) within (0, 2] and an untaken branch's cost at least 0.5 (1 where it costs nothing). It asserts no speed:
these machines are noisy (the figures are read, not judged).

Usage: TestBenchFigures.py MCVOLUME_BENCH DATA_DIR
"""
import json
import math
import os
import subprocess
import sys
import tempfile

SKIP = 125


def positive(figures, *keys):
    value = figures
    for key in keys:
        if not isinstance(value, dict) or key not in value:
            sys.exit("missing figure: " + ".".join(keys))
        value = value[key]
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        sys.exit("figure %s is %r, not a positive number" % (".".join(keys), value))
    return value


def main():
    bench, data = sys.argv[1], sys.argv[2]
    if not os.path.exists(os.path.join(data, "volumes", "CThead.mhd")):
        print("CThead missing from " + data)
        return SKIP
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "bench.json")
        run = subprocess.run([bench, data, "--size", "64", "--repeat", "1", "--json", path],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        print(run.stdout[-3000:])
        if run.returncode != 0:
            sys.exit("mcvolume-bench exited %d" % run.returncode)
        with open(path) as f:
            figures = json.load(f)
    positive(figures, "seconds", "reference_preview")
    if not os.environ.get("DISPLAY"):
        print("no DISPLAY: the GPU's figures are not run")
        return 0
    for key in ("first_hit_vs_peer", "first_hit_vs_peer_oblique", "sss_gpu_vs_reference",
                "interactive_frame_vs_iteration"):
        positive(figures, key)
    # An untaken branch may cost nothing (a GPU jumps over it), never less than nothing (noise
    # aside).
    if positive(figures, "untaken_branch_cost") < 0.5:
        sys.exit("untaken_branch_cost is %g: a branch nobody takes made the steps faster"
                 % figures["untaken_branch_cost"])
    for marching in ("first-hit", "ao", "sss"):
        # The coherent limit bounds every pass (within the noise); coherent passes may pass the
        # incoherent one.
        if positive(figures, "fetch_limit_fraction", marching) > 2.0:
            sys.exit("fetch_limit_fraction.%s is %g: no pass fetches at twice the limit"
                     % (marching, figures["fetch_limit_fraction"][marching]))
        positive(figures, "fetch_limit_fraction_incoherent", marching)
        positive(figures, "fetches_per_hit_pixel", marching, "filtered")
        positive(figures, "exact_crossings_vs_stepped", marching)
    # The bound on ordering the secondary rays (every pixel the same random numbers).
    for scattering in ("ao", "sss"):
        if positive(figures, "fetch_limit_fraction_same_samples", scattering) > 2.0:
            sys.exit("fetch_limit_fraction_same_samples.%s is %g: no pass fetches at twice the "
                     "limit" % (scattering, figures["fetch_limit_fraction_same_samples"][scattering]))
        positive(figures, "same_samples_speedup", scattering)
    # Interactive frames: a scale of viewport pixels per target pixel within [1, 8], and the
    # times of a frame, a full iteration and of letting go to 5 %.
    if not 1.0 <= positive(figures, "interactive_scale") <= 8.0:
        sys.exit("interactive_scale is %g, outside [1, 8]" % figures["interactive_scale"])
    for key in ("frame", "full_iteration", "to_5_percent"):
        positive(figures, "seconds", "interactive", key)
    return 0


if __name__ == "__main__":
    sys.exit(main())
