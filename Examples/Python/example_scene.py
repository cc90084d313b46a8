"""The scene both Python examples render: a scan given on the command line, or the built-in
skin-and-bone phantom, with a translucent skin over opaque bone."""
import sys

import mcvolume
from vtkmodules.vtkRenderingCore import vtkRenderWindowInteractor
import vtkmodules.vtkInteractionStyle  # noqa: F401 (the interactor's default style)


def load_volume(path, isovalues):
    """The scan at `path` with its isovalues, or the phantom with skin 500 and bone 1500."""
    if path:
        reader = mcvolume.vtkMCVolumeScanReader()
        reader.SetFileName(path)
        if not reader.Read():
            sys.exit("error: " + reader.GetErrorMessage())
        return reader.GetOutput(), isovalues or sys.exit("error: give at least one isovalue")
    phantom = mcvolume.vtkMCVolumePhantomSource()
    phantom.SetDimensions(64, 64, 64)
    phantom.Update()
    return phantom.GetOutput(), [500.0, 1500.0]


def surfaces(isovalues):
    """One isosurface per value, with the library's presets: with several, the first is a
    translucent skin, the others bone."""
    iso = mcvolume.vtkMCVolumeIsosurface
    result = []
    for k, value in enumerate(isovalues):
        surface = iso()
        surface.ApplyPreset(iso.DefaultPreset(k, len(isovalues)))
        surface.SetValue(value)
        result.append(surface)
    return result


def make_scene(volume, isovalues, size=256):
    """The scene both examples hand to their backend: the surfaces, the preview preset, the
    library's framing of the volume and a size x size image."""
    scene = mcvolume.vtkMCVolumeScene()
    for surface in surfaces(isovalues):
        scene.AddIsosurface(surface)
    scene.GetSettings().ApplyPreset(mcvolume.vtkMCVolumeRenderSettings.PRESET_PREVIEW)
    scene.FrameBounds(volume.GetBounds())
    scene.SetImageSize(size, size)
    return scene


def interact(window):
    """An interactor on `window` that keeps refining while idle: each still render adds an
    iteration; while the user drags, the interactor asks for 15 frames/s and the mapper draws
    interactive frames (Documentation/VTKMapper.md). Needs a real display."""
    interactor = vtkRenderWindowInteractor()
    interactor.SetRenderWindow(window)
    interactor.AddObserver("TimerEvent", lambda *a: window.Render())
    interactor.Initialize()
    interactor.CreateRepeatingTimer(30)
    interactor.Start()
