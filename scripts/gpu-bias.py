#!/usr/bin/python3
"""GPU bias against the reference on every scan of ../shared/data (issue 10).

    /usr/bin/python3 scripts/gpu-bias.py BUILD_DIR DATA_DIR OUT.md [--spp N] [--size N]
                                         [--scene JSON] [--scans A,B] [--gpu-args ARGS]
                                         [--cache DIR]

Renders each scan with both renderers through mcvolume-render at default settings (preview
preset, Grace Cathedral, independent seeds), and for every Monte-Carlo layer prints its relative
bias, (mean GPU - mean reference) / mean reference over the pixels where both hit the same
surface, with the standard error from the two renders' per-pixel variances. A layer's bias is
significant where it is beyond three standard errors. Writes the table to OUT.md.
"""
import argparse
import hashlib
import os
import shlex
import subprocess
import sys
import tempfile

import numpy as np

# Isovalues from ../shared/data/README.md (HeadMRVolume: its 75th and 95th percentiles).
SCANS = [("CThead", 700, 1700), ("engine", 80, 190), ("tooth", 120, 200), ("headsq", 700, 1500),
         ("HeadMRVolume", 42, 95)]
LAYERS = ["beauty.diffuse", "beauty.specular", "ao", "ao.bent", "sss", "composite"]


def layers(mcvolume, path):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    reader = mcvolume.vtkMCVolumeEXRReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput().GetPointData()
    return {data.GetArrayName(i): vtk_to_numpy(data.GetArray(i)).astype(np.float64)
            for i in range(data.GetNumberOfArrays())}


def bias(gpu, ref, name, matched):
    """Relative bias and its standard error; a direction layer (ao.bent) relative to the
    reference's mean length, since its components cancel. Over the pixels where both hit the same
    surface or, `matched`, only where they also hit it at the same place (depths within 1e-4 of
    each other, a small fraction of a voxel at these distances): that leaves out what the first
    hit's step bias passes on to the layer."""
    both = (gpu["hit.surface"] >= 0) & (gpu["hit.surface"] == ref["hit.surface"])
    if matched:
        depth = np.abs(gpu["hit.depth"] - ref["hit.depth"]) <= 1e-4 * np.abs(ref["hit.depth"])
        both &= depth.reshape(both.shape)
    g, r = gpu[name][both], ref[name][both]
    gv, rv = gpu[name + ".var"][both], ref[name + ".var"][both]
    if name == "ao.bent":
        scale = np.linalg.norm(r, axis=1).sum()
        return (np.linalg.norm((g - r).sum(axis=0)) / scale,
                np.sqrt(gv.sum() + rv.sum()) / scale)
    mean = r.sum()
    if abs(mean) < 1e-12:
        return None
    return (g.sum() - r.sum()) / mean, np.sqrt(gv.sum() + rv.sum()) / abs(mean)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build")
    parser.add_argument("data")
    parser.add_argument("out")
    parser.add_argument("--spp", type=int, default=32)
    parser.add_argument("--size", type=int, default=128)
    parser.add_argument("--scans", help="comma-separated scan names (default: all)")
    parser.add_argument("--gpu-args", default="", help="extra mcvolume-render options for the "
                        "GPU's renders, e.g. '--crossings stepped'")
    parser.add_argument("--cache", help="a folder that keeps the reference's renders between "
                        "runs with the same options")
    parser.add_argument("--scene", help='scene keys for both renders, e.g. '
                        '\'{"sampling": {"step_factor": 0.25}}\'')
    args = parser.parse_args(argv)
    sys.path.insert(0, os.path.join(args.build, "lib", "python3", "site-packages"))
    import mcvolume
    render = os.path.join(args.build, "bin", "mcvolume-render")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for scan, inner, outer in SCANS:
            if args.scans and scan not in args.scans.split(","):
                continue
            outputs = {}
            for seed, renderer in ((11, "gpu"), (12, "reference")):
                out = os.path.join(tmp, "%s-%s.exr" % (scan, renderer))
                if renderer == "reference" and args.cache:
                    os.makedirs(args.cache, exist_ok=True)
                    key = "%s-%d-%d-%s" % (scan, args.spp, args.size,
                                           hashlib.sha1((args.scene or "").encode()).hexdigest()[:8])
                    out = os.path.join(args.cache, key + ".exr")
                    if os.path.exists(out):
                        outputs[renderer] = layers(mcvolume, out)
                        continue
                command = [render, "--input", os.path.join(args.data, "volumes", scan + ".mhd"),
                           "--iso", str(inner), str(outer), "--env",
                           os.path.join(args.data, "envmaps", "grace.hdr"), "--renderer", renderer,
                           "--size", "%dx%d" % (args.size, args.size), "--spp", str(args.spp),
                           "--seed", str(seed), "--output", out, "--png", "none", "--quiet"]
                if args.scene:
                    scene = os.path.join(tmp, "scene.json")
                    with open(scene, "w") as f:
                        f.write(args.scene)
                    command += ["--scene", scene]
                if renderer == "gpu":
                    command += shlex.split(args.gpu_args)
                subprocess.run(command, check=True)
                outputs[renderer] = layers(mcvolume, out)
            for name in LAYERS:
                b = bias(outputs["gpu"], outputs["reference"], name, False)
                m = bias(outputs["gpu"], outputs["reference"], name, True)
                if b and m:
                    rows.append((scan, name, b, m))
                    print("%-13s %-16s bias %+7.3f %% +- %.3f %%; same hit place %+7.3f %% +- %.3f %%"
                          % (scan, name, 100 * b[0], 100 * b[1], 100 * m[0], 100 * m[1]), flush=True)
    with open(args.out, "w") as f:
        f.write("| scan | layer | relative bias | standard error | beyond 3 s.e. | "
                "at the same hit place | standard error | beyond 3 s.e. |\n"
                "|---|---|---|---|---|---|---|---|\n")
        for scan, name, b, m in rows:
            f.write("| %s | %s | %+.3f %% | %.3f %% | %s | %+.3f %% | %.3f %% | %s |\n" % (
                scan, name, 100 * b[0], 100 * b[1], "yes" if abs(b[0]) > 3 * b[1] else "no",
                100 * m[0], 100 * m[1], "yes" if abs(m[0]) > 3 * m[1] else "no"))


if __name__ == "__main__":
    main(sys.argv[1:])
