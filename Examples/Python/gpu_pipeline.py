#!/usr/bin/env python3
"""A VTK pipeline with the GPU mapper: reader -> vtkMCVolumeMapper -> vtkVolume -> render window.

    xvfb-run -a /usr/bin/python3 gpu_pipeline.py [VOLUME.mhd ISO [ISO ...]] [--frames N] [--out F.exr]
                                                  [--interactive]

Each render adds one progressive iteration of every pass to the window's image; after --frames
renders the layers are written to an EXR (the same layers the reference renderer writes).
--interactive opens an interactor instead (on a real display). Without a volume it renders the
built-in skin-and-bone phantom. Needs the build's lib/python3/site-packages on PYTHONPATH.
"""
import argparse
import sys

import example_scene
import mcvolume
from vtkmodules.vtkRenderingCore import vtkRenderWindow, vtkRenderer, vtkVolume


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("volume", nargs="?")
    parser.add_argument("iso", nargs="*", type=float)
    parser.add_argument("--frames", type=int, default=8)
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--out", default="gpu.exr")
    parser.add_argument("--interactive", action="store_true")
    args = parser.parse_args(argv)

    volume, isovalues = example_scene.load_volume(args.volume, args.iso)

    mapper = mcvolume.vtkMCVolumeMapper()  # the OpenGL implementation, by VTK's object factory
    mapper.SetInputData(volume)
    mapper.SetScene(example_scene.make_scene(volume, isovalues, args.size))

    actor = vtkVolume()
    actor.SetMapper(mapper)
    renderer = vtkRenderer()
    renderer.AddVolume(actor)
    window = vtkRenderWindow()
    window.SetSize(args.size, args.size)
    window.AddRenderer(renderer)
    renderer.SetActiveCamera(mapper.GetScene().GetCamera())

    if args.interactive:
        example_scene.interact(window)
        return

    window.SetOffScreenRendering(1)
    for _ in range(args.frames):
        window.Render()
    print("%d progressive iterations shown" % mapper.GetStatistics().GetIterations())
    if not mapper.RenderLayers(renderer, actor, args.frames):
        sys.exit("error: the GPU render failed")
    print(mapper.GetStatistics().GetPlanDescription(), end="")
    writer = mcvolume.vtkMCVolumeEXRWriter()
    writer.SetFileName(args.out)
    writer.SetInputData(mapper.GetLayers())
    writer.Write()
    if writer.GetErrorCode():
        sys.exit("error: cannot write " + args.out)
    print("rendered %d iterations in %.2f s; wrote %s" % (mapper.GetStatistics().GetIterations(),
                                                          mapper.GetStatistics().GetRenderTime(), args.out))


if __name__ == "__main__":
    main(sys.argv[1:])
