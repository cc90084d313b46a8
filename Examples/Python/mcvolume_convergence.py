#!/usr/bin/env python3
"""Error against run time of both renderers and several sampling configurations on one scene.

    mcvolume-convergence [--scene S.json] --name NAME --out DIR [--size N] [--max-iterations N]
                         [--reference-iterations N] [--renderers reference,gpu]
                         [--configs paper-random,mis-sobol-adaptive,paper] [--gpu-configs ...]
                         [--denoise CONFIG,...]

A configuration is `paper` (the paper's estimator and samplers, its look) or
STRATEGY-SEQUENCE[-adaptive][-focus][-compensated]: STRATEGY paper, bsdf, environment or mis
(with the unbiased estimator), SEQUENCE random or sobol, `adaptive` for adaptive sampling,
`focus` for the paper's focus warp as the lobe sampler (else the Phong lobe), `compensated` for
pbrt-v4's MIS compensation. `paper-random` is the unbiased estimator with the paper's samplers:
what every ratio is measured against ("speed-up").

1. A converged reference: the CPU reference, mis-random (independent samples, so its variance
   estimate, subtracted below, is exact), --reference-iterations progressive iterations of the
   scene's preset (default 4x the largest count measured).
2. Every renderer and configuration (--gpu-configs for the GPU, default --configs) at 1, 2, 4, ...
   --max-iterations iterations, each an independent render (its own seed) through
   mcvolume-render, timed by the renderer (RenderTime).
   With --denoise, every run of those configurations is also denoised (mcvolume.denoise, Open
   Image Denoise) and its composite.denoised measured as the series CONFIG+oidn, timed as the
   render plus the denoiser.
3. For every layer, over the pixels where the run and the reference hit the same surface: RMSE
   against the converged reference, with the reference's own noise (its variance of the mean)
   subtracted; relative RMSE (RMSE / RMS of the reference layer); relative MSE
   (mean of (x - r)^2 / (r^2 + 0.01)); the RMSE predicted from the run's own variance; the mean
   shift (mean(x - r) / mean(r), a denoiser's brightness bias); and the hit position error in
   voxels. Without --scene the scene is the skin-and-bone phantom under the analytic sky
   (`--input phantom:skin-and-bone`).

Writes DIR/NAME.csv and NAME-meta.json, one log-log plot per layer DIR/NAME-LAYER.png (error
against seconds, the predicted error dashed, a 1/sqrt(t) guide), and DIR/NAME.md: the slope of
each composite curve, the time to reach 1 % and 0.1 % relative RMSE (interpolated, or
extrapolated from the last run at 1/sqrt(t), or "never" where a bias floor lies above the
target), that floor, and a per-layer table of errors and floors. --summarize redoes the plots and
the summary from the CSV. The GPU series are skipped, with a note, where no OpenGL 3.2 context
can be created (run under xvfb-run -a).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

import mcvolume
from vtkmodules.util.numpy_support import vtk_to_numpy

# Layer names from the one table the renderers write (vtkMCVolumeLayerTable).
TABLE = mcvolume.vtkMCVolumeLayerTable
NAMES = [TABLE.GetLayerName(i) for i in range(TABLE.GetNumberOfLayers())]
COMPOSITE = TABLE.GetLayerName(TABLE.COMPOSITE)
POSITION = TABLE.GetLayerName(TABLE.HIT_POSITION)
SURFACE = TABLE.GetLayerName(TABLE.HIT_SURFACE)
# The composite and every layer with its own sample count (the bent normal is AO's by-product).
MC_LAYERS = [COMPOSITE] + [name for name in NAMES if TABLE.HasSampleCount(name)]
CSV_COLUMNS = ["scene", "renderer", "config", "iterations", "seconds", "layer", "rmse", "rmse_raw",
               "rel_rmse", "rel_mse", "predicted_rmse", "rms_ref", "mismatched_pixels", "mean_shift"]
DENOISED = "+oidn"
BASELINE = "paper-random"
STRATEGIES = ("paper", "bsdf", "environment", "mis")
SEQUENCES = ("random", "sobol")


def config_flags(config):
    """mcvolume-render's flags for a configuration name (module docstring); ValueError if bad."""
    if config == "paper":
        return ["--estimator", "paper", "--strategy", "paper", "--sequence", "random", "--adaptive", "off"]
    parts = config.split("-")
    extras = set(parts[2:])
    if len(parts) < 2 or parts[0] not in STRATEGIES or parts[1] not in SEQUENCES or \
            not extras <= {"adaptive", "focus", "compensated"}:
        raise ValueError("unknown configuration '%s'" % config)
    return ["--estimator", "unbiased", "--strategy", parts[0], "--sequence", parts[1],
            "--adaptive", "on" if "adaptive" in extras else "off",
            "--lobe-sampler", "focus" if "focus" in extras else "phong",
            "--env-compensation", "on" if "compensated" in extras else "off"]


def color(renderer, config, configs):
    """One colour per configuration; the GPU's series dashed-dotted in the same colour."""
    import matplotlib
    palette = matplotlib.colormaps["tab10"]
    return palette(configs.index(config) % 10) if config in configs else "black"


def render(tool, scene, out_dir, tag, renderer, config, iterations, seed, size):
    """One mcvolume-render run; returns (layers as numpy arrays, report) or (None, message)."""
    exr = os.path.join(out_dir, tag + ".exr")
    report = os.path.join(out_dir, tag + ".json")
    command = [tool, "--quiet", "--renderer", renderer] + config_flags(config) + [
               "--spp", str(iterations), "--seed", str(seed), "--size", "%dx%d" % (size, size),
               "--output", exr, "--png", "none", "--report", report]
    command += ["--scene", scene] if scene else ["--input", "phantom:skin-and-bone"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        return None, (done.stderr or done.stdout).strip()
    reader = mcvolume.vtkMCVolumeEXRReader()
    reader.SetFileName(exr)
    reader.Update()
    image = reader.GetOutput()
    pd = image.GetPointData()
    layers = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)).astype(np.float64).reshape(
        image.GetNumberOfPoints(), -1) for i in range(pd.GetNumberOfArrays())}
    layers["image"] = image
    with open(report) as f:
        info = json.load(f)
    os.remove(exr)
    os.remove(report)
    return layers, info


def denoised(run):
    """The run with its composite replaced by the denoiser's (no variance: nothing predicted), and
    the denoiser's seconds."""
    import time
    start = time.perf_counter()
    image = mcvolume.denoise(run["image"])
    seconds = time.perf_counter() - start
    out = {k: v for k, v in run.items() if k != TABLE.GetVarianceName(COMPOSITE)}
    out[COMPOSITE] = vtk_to_numpy(image.GetPointData().GetArray(COMPOSITE + ".denoised")).astype(
        np.float64).reshape(image.GetNumberOfPoints(), -1)
    return out, seconds


def layer_errors(run, ref, voxel, layers=None):
    """Error figures of every layer present in both (or of `layers`), over pixels hit on the same
    surface."""
    same = (run[SURFACE][:, 0] == ref[SURFACE][:, 0]) & (ref[SURFACE][:, 0] >= 0)
    rows = {}
    for layer in layers or MC_LAYERS:
        if layer not in run or layer not in ref:
            continue
        x = run[layer][same, :3]
        r = ref[layer][same, :3]
        mse = float(np.mean((x - r) ** 2))
        var = TABLE.GetVarianceName(layer)
        ref_var = float(np.mean(ref[var][same])) if var in ref else 0.0
        corrected = max(mse - ref_var, 0.0)
        rms_ref = float(np.sqrt(np.mean(r ** 2)))
        predicted = float(np.sqrt(np.mean(run[var][same]))) if var in run else 0.0
        rows[layer] = {
            "rms_ref": rms_ref,
            "rmse": math.sqrt(corrected),
            "rmse_raw": math.sqrt(mse),
            "rel_rmse": math.sqrt(corrected) / rms_ref if rms_ref > 0 else float("nan"),
            "rel_mse": float(np.mean((x - r) ** 2 / (r ** 2 + 0.01))),
            "predicted": predicted,
            "mean_shift": float(np.mean(x - r) / np.mean(r)) if np.mean(r) > 0 else float("nan"),
        }
    hits = mcvolume.vtkMCVolumeLayerComparison()
    hits.SetTestData(run["image"])
    hits.SetBaselineData(ref["image"])
    hits.SetVoxelSize(voxel)
    hits.CompareHits()
    rows[POSITION] = {"rmse": hits.GetPositionRMSError(), "rmse_raw": hits.GetPositionErrorQuantile(1.0),
                      "rel_rmse": float("nan"), "rel_mse": float("nan"), "predicted": 0.0,
                      "mean_shift": float("nan")}
    mismatched = int(hits.GetNumberOfMismatchedPixels())
    return rows, mismatched


def slope(points):
    """Least-squares slope of log(error) against log(seconds)."""
    pts = [(t, e) for t, e in points if t > 0 and e > 0]
    if len(pts) < 2:
        return float("nan")
    x = np.log([t for t, _ in pts])
    y = np.log([e for _, e in pts])
    return float(np.polyfit(x, y, 1)[0])


def time_to_reach(points, target, floor):
    """Seconds to reach a relative error: interpolated in log-log between measured points, or
    extrapolated from the last point at 1/sqrt(t) (marked; the asymptote of any estimator with a
    finite variance, where a slope fitted to a few heavy-tailed points is not), or None where a
    bias floor lies above the target."""
    pts = sorted((t, e) for t, e in points if t > 0 and e > 0)
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if e0 >= target >= e1:
            if e0 == e1:
                return t0, False
            a = math.log(target / e0) / math.log(e1 / e0)
            return math.exp(math.log(t0) + a * math.log(t1 / t0)), False
    if pts and pts[0][1] <= target:
        return pts[0][0], False
    if not pts or (floor is not None and floor >= target):
        return None, True
    t_last, e_last = pts[-1]
    return t_last * (e_last / target) ** 2, True


def plot(name, layer, series, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=110)
    guide = None
    configs = sorted({config for _, config in series})
    for (renderer, config), rows in series.items():
        pts = [(r["seconds"], r[layer]["rmse"]) for r in rows if layer in r and r[layer]["rmse"] > 0]
        if not pts:
            continue
        c = color(renderer, config, configs)
        t, e = zip(*pts)
        ax.loglog(t, e, "o-" if renderer == "reference" else "s-.", color=c,
                  label="%s, %s" % (renderer, config))
        if layer != POSITION and not config.endswith(DENOISED):
            p = [r[layer]["predicted"] for r in rows if layer in r and r[layer]["rmse"] > 0]
            ax.loglog(t, p, "--", color=c, alpha=0.4)
        if guide is None and layer != POSITION:
            guide = (t[0], e[0], t[-1])
    if guide:
        t0, e0, t1 = guide
        ts = np.geomspace(t0, t1, 8)
        ax.loglog(ts, e0 * np.sqrt(t0 / ts), ":", color="grey", label="1/sqrt(t)")
    ax.set_xlabel("seconds (renderer's own time)")
    ax.set_ylabel("RMSE in voxels" if layer == POSITION else "RMSE against converged reference")
    ax.set_title("%s: %s (dashed: predicted from the variance)" % (name, layer), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    path = os.path.join(out_dir, "%s-%s.png" % (name, layer.replace(".", "-")))
    fig.savefig(path)
    plt.close(fig)
    return path


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", help="scene JSON (default: the built-in skin-and-bone scene)")
    parser.add_argument("--name", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--size", type=int, default=128)
    parser.add_argument("--max-iterations", type=int, default=64)
    parser.add_argument("--reference-iterations", type=int, default=0)
    parser.add_argument("--renderers", default="reference,gpu")
    parser.add_argument("--configs", default="%s,mis-sobol-adaptive,paper" % BASELINE)
    parser.add_argument("--gpu-configs", help="the GPU's configurations (default: --configs)")
    parser.add_argument("--denoise", default="",
                        help="configurations whose runs are also measured denoised (CONFIG+oidn)")
    parser.add_argument("--render", default="mcvolume-render", help="path to mcvolume-render")
    parser.add_argument("--summarize", action="store_true",
                        help="only redo the plots and the summary from DIR/NAME.csv and NAME-meta.json")
    args = parser.parse_args(argv)
    if args.summarize:
        summarize(args.out, args.name)
        return
    if args.max_iterations < 1 or args.size < 4:
        sys.exit("mcvolume-convergence: error: --max-iterations must be >= 1 and --size >= 4")
    configs = {"reference": args.configs.split(","),
               "gpu": (args.gpu_configs or args.configs).split(",")}
    try:
        for config in configs["reference"] + configs["gpu"]:
            config_flags(config)
    except ValueError as e:
        sys.exit("mcvolume-convergence: error: %s" % e)
    if args.scene and not os.path.isfile(args.scene):
        sys.exit("mcvolume-convergence: error: cannot open scene file '%s'" % args.scene)
    os.makedirs(args.out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="mcv-convergence-")
    counts = [2 ** k for k in range(int(math.log2(args.max_iterations)) + 1)]
    ref_iterations = args.reference_iterations or 4 * counts[-1]

    print("converged reference: %d iterations ..." % ref_iterations, flush=True)
    ref, ref_info = render(args.render, args.scene, work, "converged", "reference", "mis-random",
                           ref_iterations, 100003, args.size)
    if ref is None:
        sys.exit("mcvolume-convergence: error: the converged reference failed: " + ref_info)
    voxel = ref_info["voxel_size"]
    notes = []
    table = []
    for renderer in args.renderers.split(","):
        for config in configs.get(renderer, []):
            for n in counts:
                run, info = render(args.render, args.scene, work, "run", renderer, config, n, n, args.size)
                if run is None:
                    notes.append("%s, %s: not measured (%s)" % (renderer, config, info))
                    break
                if info["renderer"] != renderer:
                    notes.append("%s, %s: not measured (fell back to %s)" % (renderer, config, info["renderer"]))
                    break
                measured = [(config, info["seconds"], run, None)]
                if config in args.denoise.split(","):
                    clean, seconds = denoised(run)
                    measured.append((config + DENOISED, info["seconds"] + seconds, clean, [COMPOSITE, POSITION]))
                for name, seconds, layers, which in measured:
                    errors, mismatched = layer_errors(layers, ref, voxel, which)
                    print("%-9s %-33s %4d it %8.3f s  composite rel. rmse %.4f (predicted %.4f)" % (
                        renderer, name, n, seconds, errors[COMPOSITE]["rel_rmse"],
                        errors[COMPOSITE]["predicted"] / max(errors[COMPOSITE]["rms_ref"], 1e-30)), flush=True)
                    for layer, e in errors.items():
                        table.append([args.name, renderer, name, n, "%.6g" % seconds, layer,
                                      "%.6g" % e["rmse"], "%.6g" % e["rmse_raw"], "%.6g" % e["rel_rmse"],
                                      "%.6g" % e["rel_mse"], "%.6g" % e["predicted"],
                                      "%.6g" % e.get("rms_ref", float("nan")), mismatched,
                                      "%.6g" % e["mean_shift"]])

    csv_path = os.path.join(args.out, args.name + ".csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(CSV_COLUMNS)
        w.writerows(table)
    meta = {"size": args.size, "scene": os.path.basename(args.scene) if args.scene else None,
            "reference_iterations": ref_iterations,
            "reference_error": ref_info["estimated_rms_error"].get(COMPOSITE, float("nan")), "notes": notes}
    with open(os.path.join(args.out, args.name + "-meta.json"), "w") as f:
        json.dump(meta, f, indent=2)
    if not os.listdir(work):
        os.rmdir(work)
    summarize(args.out, args.name)


def load_series(csv_path):
    """The CSV back as {(renderer, config): [row per iteration count]}, rows by layer."""
    series = {}
    with open(csv_path) as f:
        for r in csv.DictReader(f):
            rows = series.setdefault((r["renderer"], r["config"]), [])
            n = int(r["iterations"])
            if not rows or rows[-1]["iterations"] != n:
                rows.append({"iterations": n, "seconds": float(r["seconds"]),
                             "mismatched": int(r["mismatched_pixels"])})
            rows[-1][r["layer"]] = {"rmse": float(r["rmse"]), "rmse_raw": float(r["rmse_raw"]),
                                    "rel_rmse": float(r["rel_rmse"]), "rel_mse": float(r["rel_mse"]),
                                    "predicted": float(r["predicted_rmse"]), "rms_ref": float(r["rms_ref"]),
                                    "mean_shift": float(r.get("mean_shift") or "nan")}
    return series


def bias_floor(row, layer):
    """Relative bias at a row: sqrt(MSE - predicted^2) / RMS(ref) where the measured error exceeds
    the predicted noise by more than sqrt(2); None otherwise."""
    e = row[layer]
    bias2 = e["rmse"] ** 2 - e["predicted"] ** 2
    if bias2 > e["predicted"] ** 2 and e["rms_ref"] > 0:
        return math.sqrt(bias2) / e["rms_ref"]
    return None


def denoiser_summary(series, reach):
    """The denoiser judged as a sampler: for each configuration measured raw and CONFIG+oidn, the
    error at the smallest count (about equal time: the denoiser adds well under a second), the
    times to 5 % and 1 % and the seconds of sampling the denoiser saves there, and its mean shift
    (brightness bias) and error at the largest count."""
    pairs = [(key, (key[0], key[1] + DENOISED)) for key in series
             if not key[1].endswith(DENOISED) and (key[0], key[1] + DENOISED) in series]
    if not pairs:
        return []
    md = ["", "Denoised (Open Image Denoise, RT filter, albedo and normal guides) against raw: the "
          "error of the first run (denoiser's seconds added), the times to 5 % and 1 % and the "
          "sampling seconds the denoiser saves there, and at the largest count its relative error "
          "and mean shift (mean(x - r) / mean(r)).", "",
          "| renderer | configuration | first run: raw / denoised | 5 %: raw / denoised (saved) | "
          "1 %: raw / denoised (saved) | largest count: raw / denoised | denoised mean shift |",
          "|---|---|---|---|---|---|---|"]

    def fmt(t):
        return "—" if t[0] is None else ("~%.3g s" if t[1] else "%.3g s") % t[0]

    def saved(raw, clean):
        return "" if raw[0] is None or clean[0] is None else " (%.3g s)" % (raw[0] - clean[0])

    for raw_key, clean_key in pairs:
        raw, clean = series[raw_key], series[clean_key]
        cells = ["%.2g %% at %.3g s / %.2g %% at %.3g s" % (
            100 * raw[0][COMPOSITE]["rel_rmse"], raw[0]["seconds"],
            100 * clean[0][COMPOSITE]["rel_rmse"], clean[0]["seconds"])]
        for target in (0.05, 0.01):
            r, c = reach(raw, target, raw_key[1]), reach(clean, target, clean_key[1])
            cells.append("%s / %s%s" % (fmt(r), fmt(c), saved(r, c)))
        cells.append("%.2g %% / %.2g %%" % (100 * raw[-1][COMPOSITE]["rel_rmse"],
                                            100 * clean[-1][COMPOSITE]["rel_rmse"]))
        cells.append("%+.2g %%" % (100 * clean[-1][COMPOSITE]["mean_shift"]))
        md.append("| %s | %s | %s |" % (raw_key[0], raw_key[1], " | ".join(cells)))
    return md


def summarize(out, name):
    """Plots and the Markdown summary from NAME.csv and NAME-meta.json."""
    series = load_series(os.path.join(out, name + ".csv"))
    with open(os.path.join(out, name + "-meta.json")) as f:
        meta = json.load(f)
    plots = [plot(name, layer, series, out) for layer in MC_LAYERS + [POSITION]
             if any(layer in r for rows in series.values() for r in rows)]
    md = ["# Error against run time: %s" % name, "",
          "%dx%d pixels, %s; converged reference: CPU reference, mis-random, %d iterations "
          "(its own estimated composite error %.2g, subtracted from every MSE). Errors are over the "
          "pixels where a run and the reference hit the same surface; relative RMSE is RMSE over "
          "the RMS of the reference layer. Times are the renderer's own (RenderTime). Each run is "
          "an independent render with seed = its iteration count, the same for both renderers, "
          "which therefore draw the same numbers. Speed-up: the time the reference's `%s` takes to "
          "5 %% over this series' time (both interpolated, or extrapolated at 1/sqrt(t))." % (
              meta["size"], meta["size"], ("scene " + meta["scene"]) if meta["scene"] else "the skin-and-bone phantom under the analytic sky",
              meta["reference_iterations"], meta["reference_error"], BASELINE),
          "",
          "| renderer | configuration | composite slope (log RMSE / log t) | time to 5 % | speed-up at 5 % | "
          "time to 1 % | time to 0.1 % | bias floor (rel.) | hit position RMSE (voxels) | mismatched pixels |",
          "|---|---|---|---|---|---|---|---|---|---|"]

    def reach(rows, target, config=""):
        # A denoised composite has no variance to split its error into noise and bias: its times
        # are those its measured error reaches (its brightness bias is the mean shift).
        rel = [(r["seconds"], r[COMPOSITE]["rel_rmse"]) for r in rows]
        floor = None if config.endswith(DENOISED) else bias_floor(rows[-1], COMPOSITE)
        return time_to_reach(rel, target, floor)

    base = series.get(("reference", BASELINE))
    base5 = reach(base, 0.05)[0] if base else None
    for (renderer, config), rows in series.items():
        last = rows[-1]
        floor = None if config.endswith(DENOISED) else bias_floor(last, COMPOSITE)

        def fmt_time(target):
            t, extrapolated = reach(rows, target, config)
            if t is None:
                return "never (floor)" if floor is not None and floor >= target else "—"
            return ("~%.3g s" if extrapolated else "%.3g s") % t

        t5 = reach(rows, 0.05, config)[0]
        speedup = "%.3g×" % (base5 / t5) if base5 and t5 else "—"
        if config.endswith(DENOISED):
            bias = "mean shift %+.2g %%" % (100 * last[COMPOSITE]["mean_shift"])
        else:
            bias = ("%.2g %%" % (100 * floor)) if floor is not None else "below the noise"
        md.append("| %s | %s | %.2f | %s | %s | %s | %s | %s | %.4f | %d |" % (
            renderer, config, slope([(r["seconds"], r[COMPOSITE]["rmse"]) for r in rows]),
            fmt_time(0.05), speedup, fmt_time(0.01), fmt_time(0.001), bias,
            last[POSITION]["rmse"], last["mismatched"]))
    md += ["", "~: extrapolated from the last run at 1/sqrt(t) (the asymptote of any estimator with "
           "a finite variance, where a slope fitted to a few heavy-tailed points is not)."]
    md += denoiser_summary(series, reach)
    md += ["", "Per layer at the largest count: relative RMSE, and the bias floor where the error "
           "exceeds the predicted noise by more than sqrt(2) (sqrt(MSE - predicted^2) over the "
           "reference's RMS).", "",
           "| renderer | configuration | " + " | ".join(MC_LAYERS) + " |",
           "|---|---|" + "---|" * len(MC_LAYERS)]
    for (renderer, config), rows in series.items():
        if config.endswith(DENOISED):
            continue  # its composite only, in the denoiser's table above
        cells = []
        for layer in MC_LAYERS:
            if layer not in rows[-1]:
                cells.append("—")
                continue
            last = rows[-1]
            floor = bias_floor(last, layer)
            where = ""
            if floor is not None:
                # The noise falls to the floor at t_last (predicted / floor)^2.
                meets = last["seconds"] * (last[layer]["predicted"] / (floor * last[layer]["rms_ref"])) ** 2
                where = ", floor %.2g %% (noise below it from %s)" % (
                    100 * floor, "the first run" if meets < rows[0]["seconds"] else "%.2g s" % meets)
            cells.append("%.2g %%%s" % (100 * last[layer]["rel_rmse"], where))
        md.append("| %s | %s | %s |" % (renderer, config, " | ".join(cells)))
    md += ["", "A slope of -0.5 is Monte-Carlo convergence (error ~ 1/sqrt(t)); the curve flattens "
           "where the predicted noise falls to the floor. Under the Sobol' sequence the error falls "
           "below the one predicted from the variance (stratified samples are not independent: the "
           "sample variance over-estimates the error of their mean). The `paper` estimator is biased by design "
           "(unnormalised lobes). The GPU's floors come from its march: the first hit's step and "
           "bisections (hit position), and above all the AO pass's few large steps (10 x 2 voxels "
           "by default), which miss occluders the reference's exact test finds.", ""]
    md += ["- " + n for n in meta.get("notes", [])]
    md += [""] + ["![%s](%s)" % (os.path.basename(p), os.path.basename(p)) for p in plots]
    with open(os.path.join(out, name + ".md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("wrote %s.md and %d plots" % (os.path.join(out, name), len(plots)))


if __name__ == "__main__":
    main(sys.argv[1:])
