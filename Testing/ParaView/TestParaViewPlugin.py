"""The ParaView plugin end to end, under pvpython (Documentation/ParaView.md).

    xvfb-run -a pvpython TestParaViewPlugin.py PLUGIN DATA_DIR BASELINE_PNG TEMP_DIR

Loads the plugin, opens CThead from the shared data, picks the "Monte-Carlo Isosurfaces"
representation with two isosurfaces under the Grace probe, refines it over renders of the view,
checks that a change restarts the accumulation, keeps the view's background behind the surfaces
by default and shows the probe there with "Show Environment", saves a screenshot against a
baseline image, and
exports the layers, which must match a standalone vtkMCVolumeMapper's render of the same scene
within the noise. Bad input (a missing or broken light probe, an export with no file or into a
missing folder) must give a clear error and no file, and leave the view rendering. Exits non-zero
on the first failure.
"""
import os
import sys
import tempfile

from paraview import simple as pv
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
from vtkmodules.vtkTestingRendering import vtkTesting

import mcvolume

PLUGIN, DATA, BASELINE, TEMP = sys.argv[1:5]
SIZE = 256
ISOVALUES = [700.0, 1700.0]
# ParaView's render view keeps its view angle at 30 degrees.
CAMERA = dict(position=[300, -380, 30], focal_point=[127.5, 127.5, 112], view_up=[0, 0, -1],
              view_angle=30)
PROBE = os.path.join(DATA, "envmaps", "grace.hdr")
EXPORT_ITERATIONS = 8


def check(condition, message):
    if not condition:
        sys.exit("FAIL: " + message)
    print("ok:", message)


def representation_iterations(display):
    display.SMProxy.UpdatePropertyInformation()
    return display.SMProxy.GetProperty("MCIterations").GetElement(0)


def show_in_paraview():
    pv.LoadPlugin(PLUGIN, remote=False, ns=globals())
    reader = pv.OpenDataFile(os.path.join(DATA, "volumes", "CThead.mhd"))
    view = pv.CreateRenderView()
    view.ViewSize = [SIZE, SIZE]
    view.OrientationAxesVisibility = 0
    display = pv.Show(reader, view)
    view.CameraPosition = CAMERA["position"]
    view.CameraFocalPoint = CAMERA["focal_point"]
    view.CameraViewUp = CAMERA["view_up"]
    pv.ColorBy(display, ("POINTS", "MetaImage"))
    check("Monte-Carlo Isosurfaces" in display.Representation.Available,
          "the plugin adds the representation to image data")
    display.SetRepresentationType("Monte-Carlo Isosurfaces")
    display.MCIsovalues = ISOVALUES
    display.MCMaterials = [0, 1]
    display.MCEnvironment = "Light probe file"
    display.MCEnvironmentFile = PROBE
    display.MCEnvironmentRotation = 0.0
    return view, display


def refine_and_restart(view, display):
    for _ in range(4):
        pv.Render(view)
    check(representation_iterations(display) == 4, "each render of the view adds an iteration")
    display.MCEnvironmentRotation = 90.0
    pv.Render(view)
    check(representation_iterations(display) == 1, "a change of a property restarts")
    display.MCEnvironmentRotation = 0.0
    view.CameraPosition = [301, -380, 30]
    pv.Render(view)
    check(representation_iterations(display) == 1, "a change of the camera restarts")
    view.CameraPosition = CAMERA["position"]
    for _ in range(8):
        pv.Render(view)
    check(representation_iterations(display) == 8, "the view refines again after a restart")


def corner_colour(shot):
    png = vtkPNGReader()
    png.SetFileName(shot)
    png.Update()
    return [png.GetOutput().GetScalarComponentAsDouble(1, 1, 0, c) for c in range(3)]


def compare_screenshot(view, display):
    # By default the view keeps ParaView's background; "Show Environment" puts the probe there
    # (the baseline shows it).
    shot = os.path.join(TEMP, "paraview-screenshot.png")
    pv.SaveScreenshot(shot, view, ImageResolution=[SIZE, SIZE], OverrideColorPalette="WhiteBackground")
    check(corner_colour(shot) == [255.0, 255.0, 255.0],
          "by default the view's background stays behind the surfaces (%s)" % corner_colour(shot))
    display.MCShowEnvironment = 1
    for _ in range(8):
        pv.Render(view)
    pv.SaveScreenshot(shot, view, ImageResolution=[SIZE, SIZE])
    display.MCShowEnvironment = 0
    check(max(corner_colour(shot)) < 60, "Show Environment puts the probe behind the surfaces")
    png = vtkPNGReader()
    png.SetFileName(shot)
    testing = vtkTesting()
    for argument in ["-V", BASELINE, "-T", TEMP]:
        testing.AddArgument(argument)
    result = testing.RegressionTest(png, 10.0)
    check(result == vtkTesting.PASSED, "the screenshot matches " + BASELINE)


def export_layers(display):
    path = os.path.join(TEMP, "paraview-layers.exr")
    if os.path.exists(path):
        os.remove(path)
    display.MCLayersFileName = path
    display.MCExportIterations = EXPORT_ITERATIONS
    display.SMProxy.InvokeCommand("MCExportLayers")
    check(os.path.exists(path), "Export Layers writes " + path)
    exr = mcvolume.vtkMCVolumeEXRReader()
    exr.SetFileName(path)
    exr.Update()
    return exr.GetOutput()


def standalone_layers():
    """The same scene through the library alone: scan reader, mapper, a plain render window."""
    scan = mcvolume.vtkMCVolumeScanReader()
    scan.SetFileName(os.path.join(DATA, "volumes", "CThead.mhd"))
    check(scan.Read(), "the scan reader reads CThead")
    scene = mcvolume.vtkMCVolumeScene()
    iso = mcvolume.vtkMCVolumeIsosurface
    for value, preset in zip(ISOVALUES, [iso.PRESET_SKIN, iso.PRESET_BONE]):
        surface = iso()
        surface.ApplyPreset(preset)
        surface.SetValue(value)
        scene.AddIsosurface(surface)
    probe = mcvolume.vtkMCVolumeEnvironmentReader()
    probe.SetFileName(PROBE)
    check(probe.Load(scene.GetEnvironment()), "the probe loads")
    scene.GetSettings().ApplyPreset(mcvolume.vtkMCVolumeRenderSettings.PRESET_PREVIEW)
    mapper = mcvolume.vtkMCVolumeMapper()
    mapper.SetScene(scene)
    mapper.SetInputData(scan.GetOutput())
    volume = vtkVolume()
    volume.SetMapper(mapper)
    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    camera = renderer.GetActiveCamera()
    camera.SetPosition(CAMERA["position"])
    camera.SetFocalPoint(CAMERA["focal_point"])
    camera.SetViewUp(CAMERA["view_up"])
    camera.SetViewAngle(CAMERA["view_angle"])
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(SIZE, SIZE)
    window.AddRenderer(renderer)
    window.Render()
    check(mapper.RenderLayers(renderer, volume, EXPORT_ITERATIONS), "the standalone mapper renders")
    # Kept beside the export, to look at when the two differ.
    writer = mcvolume.vtkMCVolumeEXRWriter()
    writer.SetInputData(mapper.GetLayers())
    writer.SetFileName(os.path.join(TEMP, "standalone-layers.exr"))
    writer.Write()
    return mapper.GetLayers()


def captured_stderr(action):
    """Runs action() and returns what the process wrote to its stderr (VTK's errors)."""
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as capture:
        os.dup2(capture.fileno(), 2)
        try:
            action()
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        capture.seek(0)
        return capture.read().decode(errors="replace")


def hostile_input(view, display):
    broken = os.path.join(TEMP, "broken-probe.hdr")
    with open(broken, "wb") as probe:
        probe.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 99999999 +X 99999999\n")
    for path in [os.path.join(TEMP, "no-such-probe.hdr"), broken]:
        display.MCEnvironmentFile = path
        errors = captured_stderr(lambda: pv.Render(view))
        check("cannot use the environment file '%s'" % path in errors and
              "the sky lights the scene instead" in errors, "a bad light probe is named: " + path)
        check(representation_iterations(display) >= 1, "the view still renders after " + path)
    display.MCEnvironmentFile = PROBE
    pv.Render(view)

    display.MCLayersFileName = ""
    errors = captured_stderr(lambda: display.SMProxy.InvokeCommand("MCExportLayers"))
    check("set LayersFileName" in errors, "an export with no file name says so")
    missing = os.path.join(TEMP, "no-such-folder", "layers.exr")
    display.MCLayersFileName = missing
    errors = captured_stderr(lambda: display.SMProxy.InvokeCommand("MCExportLayers"))
    check("no-such-folder" in errors and not os.path.exists(missing),
          "an export into a missing folder fails with its name and writes nothing")


def main():
    view, display = show_in_paraview()
    refine_and_restart(view, display)
    check(view.CameraViewAngle == CAMERA["view_angle"], "the view's angle is the standalone's")
    compare_screenshot(view, display)
    exported = export_layers(display)
    comparison = mcvolume.vtkMCVolumeLayerComparison()
    comparison.SetTestData(exported)
    comparison.SetBaselineData(standalone_layers())
    same = comparison.Compare()
    print(comparison.GetReport())
    check(same, "the exported layers match the standalone mapper's within the noise")
    hostile_input(view, display)


if __name__ == "__main__":
    main()
