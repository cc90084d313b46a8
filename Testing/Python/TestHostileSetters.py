"""Every numeric setter of the scene's public classes (render settings, isosurface, environment),
given NaN, +-inf or +-1e308 through Python: the render is refused with a VTK error that names the
value, or every layer it returns is finite; never a crash. (The clamping setters let NaN through,
and a finite 1e308 still overflows: this once found an Embree assertion on a NaN AO step, a crash
on a NaN or 1e308-degree environment rotation, and NaN layers from kd = 1e308.) The GPU mapper
runs the same cases where an OpenGL context can be made."""
import os
import unittest

import numpy as np

import mcvolume
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkRenderingCore import vtkCamera

from TestPythonPipeline import can_make_opengl_context

VALUES = (float("nan"), float("inf"), -float("inf"), 1e308, -1e308)
# vtkObject's own, and TimeBudget, which renders for as long as it is asked (1e9 s).
SKIPPED = {"SetDebug", "SetGlobalWarningDisplay", "SetReferenceCount", "SetObjectName",
           "SetMemkindDirectory", "SetTimeBudget"}


def scene(scene_object):
    """The small transmissive sphere every case renders, on `scene_object`'s scene."""
    surface = mcvolume.vtkMCVolumeIsosurface()
    surface.SetValue(500.0)
    surface.SetTransmission(0.5, 0.5, 0.5)
    scene_object.GetScene().AddIsosurface(surface)
    settings = scene_object.GetScene().GetSettings()
    settings.SetAmbientOcclusionRays(2)
    settings.SetSubsurfacePrimarySamples(1)
    settings.SetSubsurfaceSecondarySamples(1)
    return {"settings": settings, "isosurface": surface,
            "environment": scene_object.GetScene().GetEnvironment()}


def numeric_setters(target):
    """The Set* methods of `target` that take one or three floats, with the arity."""
    for name in sorted(dir(target)):
        if not name.startswith("Set") or name in SKIPPED:
            continue
        for arity in (1, 3):
            try:
                getattr(target, name)(*([1.0] * arity))
            except TypeError:
                continue
            yield name, arity
            break


def non_finite_layers(image):
    pd = image.GetPointData()
    return [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())
            if vtk_to_numpy(pd.GetArray(i)).dtype.kind == "f"
            and not np.isfinite(vtk_to_numpy(pd.GetArray(i))).all()]


class HostileSetters(unittest.TestCase):
    def cases(self):
        probe = scene(mcvolume.vtkMCVolumeReferenceRenderer())
        for kind, target in probe.items():
            for name, arity in numeric_setters(target):
                for value in VALUES:
                    yield kind, name, arity, value

    def check(self, render):
        # The scene itself renders (a GPU mapper fed by a pipeline, before the window has drawn
        # it, once found its input empty and refused every case).
        refused, layers, errors = render("settings", "SetLobeThreshold", 1, 0.1)
        self.assertFalse(refused, "the plain scene was refused")
        self.assertEqual(non_finite_layers(layers), [])
        count = 0
        for kind, name, arity, value in self.cases():
            with self.subTest(setter=f"{kind}.{name}", value=value):
                refused, layers, errors = render(kind, name, arity, value)
                if refused:
                    self.assertTrue(errors, "refused without a VTK error")
                else:
                    self.assertEqual(non_finite_layers(layers), [])
                count += 1
        self.assertGreater(count, 60, "the setters were not found")

    def test_reference(self):
        phantom = mcvolume.vtkMCVolumePhantomSource()
        phantom.SetPhantom(mcvolume.vtkMCVolumePhantomSource.SPHERE)
        phantom.SetDimensions(16, 16, 16)

        def render(kind, name, arity, value):
            renderer = mcvolume.vtkMCVolumeReferenceRenderer()
            renderer.SetInputConnection(phantom.GetOutputPort())
            targets = scene(renderer)
            camera = vtkCamera()
            camera.SetPosition(0, -60, 0)
            camera.SetViewUp(0, 0, 1)
            renderer.GetScene().SetCamera(camera)
            renderer.GetScene().SetImageSize(8, 8)
            errors = []
            renderer.AddObserver(vtkCommand.ErrorEvent, lambda *_: errors.append(1))
            getattr(targets[kind], name)(*([value] * arity))
            renderer.Update()
            layers = renderer.GetOutput()
            return layers.GetPointData().GetNumberOfArrays() == 0, layers, errors

        self.check(render)

    @unittest.skipUnless(can_make_opengl_context(), "no OpenGL context")
    def test_gpu(self):
        from vtkmodules.vtkRenderingCore import vtkRenderWindow, vtkRenderer, vtkVolume
        phantom = mcvolume.vtkMCVolumePhantomSource()
        phantom.SetPhantom(mcvolume.vtkMCVolumePhantomSource.SPHERE)
        phantom.SetDimensions(16, 16, 16)
        window = vtkRenderWindow()
        window.SetOffScreenRendering(1)
        window.SetSize(8, 8)
        renderer = vtkRenderer()
        window.AddRenderer(renderer)
        renderer.GetActiveCamera().SetPosition(0, -60, 0)
        renderer.GetActiveCamera().SetViewUp(0, 0, 1)
        window.Render()

        def render(kind, name, arity, value):
            mapper = mcvolume.vtkMCVolumeMapper()
            mapper.SetInputConnection(phantom.GetOutputPort())
            targets = scene(mapper)
            volume = vtkVolume()
            volume.SetMapper(mapper)
            errors = []
            mapper.AddObserver(vtkCommand.ErrorEvent, lambda *_: errors.append(1))
            getattr(targets[kind], name)(*([value] * arity))
            rendered = mapper.RenderLayers(renderer, volume, 1)
            return not rendered, mapper.GetLayers(), errors

        self.check(render)


if __name__ == "__main__":
    unittest.main()
