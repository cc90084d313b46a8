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

# Layer names come from the one table the renderers use.
COMPOSITE = mcvolume.vtkMCVolumeLayerTable.GetLayerName(mcvolume.vtkMCVolumeLayerTable.COMPOSITE)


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
    renderer.SetScene(example_scene.make_scene(volume, isovalues, args.size))
    renderer.Update()

    layers = renderer.GetOutput()
    composite = vtk_to_numpy(layers.GetPointData().GetArray(COMPOSITE))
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
