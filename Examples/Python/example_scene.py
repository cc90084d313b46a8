"""The scene both Python examples render: a scan given on the command line, or the built-in
skin-and-bone phantom, with a translucent skin over opaque bone."""
import sys

import mcvolume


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
    """One isosurface per value; with several, the first is a translucent skin."""
    result = []
    for k, value in enumerate(isovalues):
        surface = mcvolume.vtkMCVolumeIsosurface()
        surface.SetValue(value)
        if k == 0 and len(isovalues) > 1:
            surface.SetDiffuse(0.85, 0.62, 0.52)
            surface.SetTransmission(0.9, 0.6, 0.5)
            surface.SetTransmissionExponent(3.0)
        result.append(surface)
    return result
