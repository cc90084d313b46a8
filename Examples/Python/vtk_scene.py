#!/usr/bin/env python3
"""The GPU mapper in an ordinary VTK scene (Documentation/VTKMapper.md).

    xvfb-run -a /usr/bin/python3 vtk_scene.py [--data DIR] [--size N] [--frames N] [--out F.png]
                                              [--interactive]

CThead (skin and bone) stands on a PBR plinth between two mesh markers, over the renderer's
gradient background, all lit by one HDR probe: the renderer's image-based lighting, which VTK's
PBR actors read and the MC volume takes because its scene keeps the default environment. The
volume sits where the image's geometry and the vtkVolume's transform put it, hides what is behind
it and is hidden by what is in front. Writes a PNG after --frames still renders (default 24), or
opens an interactor (--interactive, on a real display): dragging shows interactive frames at the
interactor's 15 frames/s, and the picture refines again when the mouse is let go. Needs the
build's lib/python3/site-packages on PYTHONPATH and ../shared/data (or --data).
"""
import argparse
import os
import sys

import example_scene
import mcvolume
from vtkmodules.vtkFiltersSources import vtkCubeSource, vtkSphereSource
from vtkmodules.vtkIOImage import vtkHDRReader, vtkPNGWriter
from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderWindow,
                                         vtkRenderer, vtkTexture, vtkVolume,
                                         vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401


def mesh(source, colour, metallic=0.0, roughness=0.5):
    """A PBR actor of `source`: VTK lights it with the renderer's environment texture."""
    mapper = vtkPolyDataMapper()
    mapper.SetInputConnection(source.GetOutputPort())
    actor = vtkActor()
    actor.SetMapper(mapper)
    prop = actor.GetProperty()
    prop.SetInterpolationToPBR()
    prop.SetColor(*colour)
    prop.SetMetallic(metallic)
    prop.SetRoughness(roughness)
    return actor


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=os.path.join(here, "..", "..", "..", "shared", "data"))
    parser.add_argument("--size", type=int, default=480)
    parser.add_argument("--frames", type=int, default=24)
    parser.add_argument("--out", default="vtk-scene.png")
    parser.add_argument("--interactive", action="store_true")
    args = parser.parse_args(argv)

    reader = mcvolume.vtkMCVolumeScanReader()
    reader.SetFileName(os.path.join(args.data, "volumes", "CThead.mhd"))
    if not reader.Read():
        sys.exit("error: " + reader.GetErrorMessage())
    probe = vtkHDRReader()
    probe.SetFileName(os.path.join(args.data, "envmaps", "venice_sunset_1k.hdr"))
    if not probe.CanReadFile(probe.GetFileName()):
        sys.exit("error: cannot read " + probe.GetFileName())

    mapper = mcvolume.vtkMCVolumeMapper()  # the OpenGL implementation, by VTK's object factory
    mapper.SetInputData(reader.GetOutput())
    for k, value in enumerate((700.0, 1700.0)):
        surface = mcvolume.vtkMCVolumeIsosurface()
        surface.ApplyPreset(surface.DefaultPreset(k, 2))
        surface.SetValue(value)
        mapper.GetScene().AddIsosurface(surface)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    # The vtkVolume's transform places the scan, as for VTK's mappers: CThead's slices run from
    # the crown down, so a half turn about y stands it up, then a quarter-ish turn to the light.
    volume.RotateY(180.0)
    volume.RotateZ(-25.0)

    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    renderer.GradientBackgroundOn()
    renderer.SetBackground(0.05, 0.06, 0.08)
    renderer.SetBackground2(0.32, 0.36, 0.42)
    texture = vtkTexture()
    texture.SetInputConnection(probe.GetOutputPort())
    texture.SetColorModeToDirectScalars()  # the probe's HDR values, not mapped to 8 bits
    texture.InterpolateOn()
    texture.MipmapOn()
    renderer.UseImageBasedLightingOn()
    renderer.SetEnvironmentTexture(texture)
    renderer.SetEnvironmentUp(0.0, 0.0, 1.0)  # the scan's and MCVolume's +Z up
    renderer.SetEnvironmentRight(1.0, 0.0, 0.0)

    bounds = volume.GetBounds()
    centre = [0.5 * (bounds[2 * a] + bounds[2 * a + 1]) for a in range(3)]
    plinth = vtkCubeSource()
    plinth.SetBounds(bounds[0] - 30, bounds[1] + 30, bounds[2] - 30, bounds[3] + 30,
                     bounds[4] - 24, bounds[4] - 2)
    renderer.AddActor(mesh(plinth, (0.55, 0.52, 0.48), roughness=0.35))
    for offset, colour, metallic in (((-150, -95, 40), (0.85, 0.15, 0.1), 1.0),
                                     ((125, 110, 10), (0.1, 0.35, 0.9), 0.0)):
        marker = vtkSphereSource()
        marker.SetCenter(*[c + o for c, o in zip(centre, offset)])
        marker.SetRadius(22.0)
        marker.SetThetaResolution(64)
        marker.SetPhiResolution(64)
        renderer.AddActor(mesh(marker, colour, metallic=metallic, roughness=0.25))

    camera = renderer.GetActiveCamera()
    camera.SetFocalPoint(*centre)
    camera.SetPosition(centre[0] + 260, centre[1] - 560, centre[2] + 170)
    camera.SetViewUp(0, 0, 1)
    camera.SetViewAngle(35)
    renderer.ResetCameraClippingRange()

    window = vtkRenderWindow()
    window.SetSize(args.size, args.size)
    window.AddRenderer(renderer)
    if args.interactive:
        example_scene.interact(window)
        return

    window.SetOffScreenRendering(1)
    for _ in range(args.frames):
        window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    writer = vtkPNGWriter()
    writer.SetFileName(args.out)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    if writer.GetErrorCode():
        sys.exit("error: cannot write " + args.out)
    print("%d iterations; wrote %s" % (mapper.GetStatistics().GetIterations(), args.out))


if __name__ == "__main__":
    main(sys.argv[1:])
