#!/usr/bin/env python3
"""Render a volume with the MCVolume CPU reference from a VTK pipeline and write every layer.

    /usr/bin/python3 reference_render.py [VOLUME.mhd ISO [ISO ...]] [--out FILE.exr]

Without a volume it renders the built-in skin-and-bone phantom. Needs the build's
lib/python3/site-packages on PYTHONPATH (Debian's VTK Python is /usr/bin/python3).
"""
import argparse
import sys

import example_scene
import mcvolume
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkRenderingCore import vtkCamera


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("volume", nargs="?", help="a .mhd/.nrrd/.vti scan (default: phantom)")
    parser.add_argument("iso", nargs="*", type=float, help="isovalues (skin first)")
    parser.add_argument("--out", default="reference.exr")
    parser.add_argument("--size", type=int, default=256)
    args = parser.parse_args(argv)

    volume, isovalues = example_scene.load_volume(args.volume, args.iso)

    renderer = mcvolume.vtkMCVolumeReferenceRenderer()
    renderer.SetInputData(volume)
    for surface in example_scene.surfaces(isovalues):
        renderer.GetScene().AddIsosurface(surface)

    x0, x1, y0, y1, z0, z1 = volume.GetBounds()
    centre = ((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2)
    size = max(x1 - x0, y1 - y0, z1 - z0)
    camera = vtkCamera()
    camera.SetFocalPoint(centre)
    camera.SetPosition(centre[0] + 0.8 * size, centre[1] - 2.2 * size, centre[2] + 0.6 * size)
    camera.SetViewUp(0, 0, 1)
    renderer.GetScene().SetCamera(camera)
    renderer.GetScene().SetImageSize(args.size, args.size)
    renderer.GetScene().GetSettings().ApplyPreset(mcvolume.vtkMCVolumeRenderSettings.PRESET_PREVIEW)
    renderer.Update()

    layers = renderer.GetOutput()
    composite = vtk_to_numpy(layers.GetPointData().GetArray("composite"))
    print(renderer.GetStatistics().GetPlanDescription(), end="")
    print("rendered in %.2f s; composite RMS error ~ %.4f; mean composite %.4f"
          % (renderer.GetStatistics().GetRenderTime(), renderer.GetStatistics().GetEstimatedRMSError("composite"),
             composite[:, :3].mean()))

    writer = mcvolume.vtkMCVolumeEXRWriter()
    writer.SetFileName(args.out)
    writer.SetInputData(layers)
    writer.Write()
    if writer.GetErrorCode():
        sys.exit("error: cannot write " + args.out)
    print("wrote", args.out)


if __name__ == "__main__":
    main(sys.argv[1:])
