"""Denoising of a layer set with Intel Open Image Denoise (OIDN, from PyPI's `pyoidn`).

    mcvolume.denoise(layers)                      # -> the layers plus composite.denoised, ...
    mcvolume-denoise IN.exr OUT.exr [--quality high|balanced|fast]
    mcvolume-render --denoise ...                  # the same, as part of a render (and its PNG)

The composite (and the beauty, diffuse + specular) is filtered by OIDN's "RT" filter in HDR mode,
guided by the first hit's `albedo` and `hit.normal` layers, which are noise-free in both renderers
(deterministic per pixel), so they are passed as clean auxiliary images; pixels that miss the
volume (`hit.surface` < 0) show the environment, which has no noise, and keep it exactly. The denoised layers are
added beside the originals -- `composite.denoised` (RGBA, alpha kept) and `beauty.denoised` (RGB)
-- so a compositor can choose, and the raw layers and their variances keep their meaning. A
denoiser trades noise for bias: Documentation/convergence measures both.

OIDN is optional: `import mcvolume` works without it, and denoise() raises ImportError naming
`pyoidn` and the set-up script that installs it.
"""
import argparse
import os
import sys

import numpy as np

COMPOSITE, ALBEDO, NORMAL, SURFACE = "composite", "albedo", "hit.normal", "hit.surface"
DIFFUSE, SPECULAR = "beauty.diffuse", "beauty.specular"
SUFFIX = ".denoised"


def available():
    """Whether OIDN can be imported here."""
    try:
        import pyoidn  # noqa: F401
    except ImportError:
        return False
    return True


def _oidn():
    try:
        import pyoidn
    except ImportError as e:
        raise ImportError("denoising needs Intel Open Image Denoise: pip install pyoidn (scripts/setup.sh "
                          "installs it in the project's virtual environment, .venv)") from e
    return pyoidn


def _plane(image, name, components):
    """A layer as an (H, W, components) float32 array, row 0 at the top (OIDN's order)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    array = image.GetPointData().GetArray(name)
    if array is None:
        raise ValueError("the layers have no '%s' layer, which denoising needs" % name)
    width, height, _ = image.GetDimensions()
    data = vtk_to_numpy(array).astype(np.float32).reshape(height, width, -1)
    if data.shape[2] < components:
        raise ValueError("layer '%s' has %d components, not %d" % (name, data.shape[2], components))
    return np.ascontiguousarray(data[::-1, :, :components])


def _add(image, name, pixels):
    from vtkmodules.util.numpy_support import numpy_to_vtk
    flat = np.ascontiguousarray(pixels[::-1]).reshape(-1, pixels.shape[2]).astype(np.float32)
    array = numpy_to_vtk(flat, deep=1)
    array.SetName(name)
    image.GetPointData().AddArray(array)


def _filter(color, albedo, normal, quality):
    oidn = _oidn()
    if not np.all(np.isfinite(color)):
        raise ValueError("the layer to denoise holds non-finite values")
    out = oidn.denoise(np.maximum(color, 0.0), albedo=albedo, normal=normal, hdr=True,
                       clean_aux=True, quality=quality)
    return np.asarray(out, dtype=np.float32)


def denoise(layers, quality="high"):
    """A shallow copy of the layer image (vtkImageData) with composite.denoised and, when a beauty
    layer is present, beauty.denoised (diffuse + specular, those the plan rendered) added.
    quality: "high", "balanced" or "fast"."""
    from vtkmodules.vtkCommonDataModel import vtkImageData
    if quality not in ("high", "balanced", "fast"):
        raise ValueError("quality must be high, balanced or fast, not '%s'" % quality)
    albedo = np.clip(_plane(layers, ALBEDO, 3), 0.0, 1.0)
    normal = np.clip(_plane(layers, NORMAL, 3), -1.0, 1.0)
    out = vtkImageData()
    out.ShallowCopy(layers)
    composite = _plane(layers, COMPOSITE, 4)
    # Misses show the environment, which has no noise: kept exactly as rendered.
    miss = _plane(layers, SURFACE, 1)[..., 0] < 0
    result = composite.copy()
    result[..., :3] = _filter(composite[..., :3], albedo, normal, quality)
    result[miss] = composite[miss]
    _add(out, COMPOSITE + SUFFIX, result)
    # The beauty is what the plan rendered of it: diffuse, specular, or both.
    lobes = [_plane(layers, name, 3) for name in (DIFFUSE, SPECULAR)
             if layers.GetPointData().GetArray(name) is not None]
    if lobes:
        _add(out, "beauty" + SUFFIX, _filter(sum(lobes), albedo, normal, quality))
    return out


def main(argv=None):
    import mcvolume
    parser = argparse.ArgumentParser(prog="mcvolume-denoise", description=(
        "Adds composite.denoised and beauty.denoised (Intel Open Image Denoise, guided by the albedo "
        "and hit.normal layers) to an mcvolume-render EXR."))
    parser.add_argument("input", nargs="?", help="EXR written by mcvolume-render")
    parser.add_argument("output", nargs="?", help="EXR to write: every input layer plus the denoised ones")
    parser.add_argument("--check", action="store_true",
                        help="only check that OIDN can be loaded (exit 0) or not (exit 3)")
    parser.add_argument("--if-available", action="store_true",
                        help="without OIDN, exit 3 quietly and write nothing (mcvolume-render's default)")
    parser.add_argument("--quality", default="high", choices=("high", "balanced", "fast"))
    args = parser.parse_args(argv)
    if args.check or (args.if_available and not available()):
        if available():
            return 0
        if args.check:
            print("mcvolume-denoise: Open Image Denoise (pyoidn) is not installed for %s"
                  % sys.executable, file=sys.stderr)
        return 3
    if not args.input or not args.output:
        parser.error("give the input and output EXR files")
    if not os.path.isfile(args.input):
        parser.error("cannot read '%s'" % args.input)
    reader = mcvolume.vtkMCVolumeEXRReader()
    reader.SetFileName(args.input)
    reader.Update()
    if reader.GetErrorMessage() or reader.GetOutput().GetNumberOfPoints() == 0:
        print("mcvolume-denoise: error: '%s' is not an mcvolume-render EXR: %s"
              % (args.input, reader.GetErrorMessage()), file=sys.stderr)
        return 2
    try:
        denoised = denoise(reader.GetOutput(), args.quality)
    except (ImportError, ValueError, RuntimeError) as e:
        print("mcvolume-denoise: error: %s" % e, file=sys.stderr)
        return 2
    writer = mcvolume.vtkMCVolumeEXRWriter()
    writer.SetFileName(args.output)
    writer.SetInputData(denoised)
    writer.Write()
    if writer.GetErrorCode() != 0:
        print("mcvolume-denoise: error: cannot write '%s'" % args.output, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
