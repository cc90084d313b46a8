"""Python: the package imports, a pipeline renders a phantom with the reference, the layers are
the documented ones and agree with the closed form, bad input gives a VTK error, and the example
script runs."""
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import mcvolume
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkRenderingCore import vtkCamera


def can_make_opengl_context():
    """An X-only VTK needs a display; one built with OSMesa or EGL does not."""
    from vtkmodules.vtkRenderingCore import vtkRenderWindow
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (the platform's window class)
    return vtkRenderWindow().GetClassName() != "vtkXOpenGLRenderWindow" or bool(os.environ.get("DISPLAY"))


def camera(position, focal=(0, 0, 0), up=(0, 0, 1), angle=25.0):
    c = vtkCamera()
    c.SetPosition(position)
    c.SetFocalPoint(focal)
    c.SetViewUp(up)
    c.SetViewAngle(angle)
    return c


def phantom_renderer(kind, size, isovalue):
    """The reference renderer on a phantom of size^3 voxels with one isosurface; returns the
    phantom, the renderer and the surface."""
    phantom = mcvolume.vtkMCVolumePhantomSource()
    phantom.SetPhantom(kind)
    phantom.SetDimensions(size, size, size)
    renderer = mcvolume.vtkMCVolumeReferenceRenderer()
    renderer.SetInputConnection(phantom.GetOutputPort())
    surface = mcvolume.vtkMCVolumeIsosurface()
    surface.SetValue(isovalue)
    renderer.GetScene().AddIsosurface(surface)
    return phantom, renderer, surface


class PythonPipeline(unittest.TestCase):
    def test_classes_are_wrapped(self):
        for name in ("vtkMCVolumeReferenceRenderer", "vtkMCVolumeIsosurface",
                     "vtkMCVolumeRenderSettings", "vtkMCVolumeEnvironment",
                     "vtkMCVolumePhantomSource", "vtkMCVolumeEXRWriter",
                     "vtkMCVolumeScanReader", "vtkMCVolumeEnvironmentReader"):
            self.assertTrue(hasattr(mcvolume, name), name)

    def test_phantom_pipeline_layers(self):
        phantom, renderer, _ = phantom_renderer(mcvolume.vtkMCVolumePhantomSource.SPHERE, 40, 500.0)
        renderer.GetScene().SetCamera(camera((0, -100, 0)))
        renderer.GetScene().SetImageSize(48, 48)
        renderer.GetScene().GetEnvironment().SetConstantColor(1.0, 1.0, 1.0)
        renderer.Update()
        pd = renderer.GetOutput().GetPointData()
        names = {pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())}
        for layer in ("hit.position", "hit.normal", "hit.gradient", "hit.depth", "hit.surface",
                      "beauty.diffuse", "beauty.specular", "beauty.fresnel", "ao", "ao.bent",
                      "composite", "beauty.diffuse.var", "ao.var", "composite.var"):
            self.assertIn(layer, names)
        self.assertNotIn("sss", names, "kt = 0: the SSS pass is left out")
        surface_id = vtk_to_numpy(pd.GetArray("hit.surface"))
        position = vtk_to_numpy(pd.GetArray("hit.position"))
        hit = surface_id == 0
        self.assertGreater(hit.sum(), 400)
        # The sphere s = 1000 (1 - r^2 / R^2) at 500 has radius R / sqrt(2).
        radius = phantom.GetRadius() / math.sqrt(2.0)
        r = np.linalg.norm(position[hit], axis=1)
        self.assertLess(np.abs(r - radius).max(), 0.05)
        # A convex sphere in a white furnace: AO is 1 but for grazing rays (a few percent) that clip the
        # interpolant's voxel-scale bumps (its normal is a central difference, not exact);
        # the diffuse layer is kd = 0.8 within noise.
        ao = vtk_to_numpy(pd.GetArray("ao"))
        print("sphere AO: mean %.5f min %.4f" % (ao[hit].mean(), ao[hit].min()))
        self.assertGreater(ao[hit].mean(), 0.98)
        diffuse = vtk_to_numpy(pd.GetArray("beauty.diffuse"))[hit, 0]
        se = math.sqrt(vtk_to_numpy(pd.GetArray("beauty.diffuse.var"))[hit, 0].sum()) / hit.sum()
        # (Cosine-weighted sampling is exact in a white furnace, f / pdf = kd: no variance at all,
        # so the tolerance has a float-rounding floor.)
        self.assertAlmostEqual(diffuse.mean(), 0.8, delta=4.5 * se + 1e-5)
        composite = vtk_to_numpy(pd.GetArray("composite"))
        self.assertTrue(np.all(np.isfinite(composite)))
        self.assertGreater(renderer.GetStatistics().GetEstimatedRMSError("composite"), 0.0)
        self.assertIn("sss: left out (kt = 0 on every surface)", renderer.GetStatistics().GetPlanDescription())
        # Every array is a row of the layer table (or its variance), with the table's channels.
        table = mcvolume.vtkMCVolumeLayerTable
        names = [table.GetLayerName(i) for i in range(table.GetNumberOfLayers())]
        for i in range(pd.GetNumberOfArrays()):
            name = pd.GetArrayName(i)
            layer = name[:-4] if name.endswith(".var") else name
            self.assertIn(layer, names)
            if name == layer:
                self.assertEqual(pd.GetArray(i).GetNumberOfComponents(), len(table.GetChannels(name)))
        self.assertIsNone(pd.GetArray(table.GetVarianceName("sss")), "a step left out writes nothing")

    def test_emission_and_translucency_from_python(self):
        """A uniform emitter seen through a transmissive plane, set up with VTK's own transfer
        function class: the emission layer is (1 - w) kt epsilon / sigma (1 - e^(-sigma d)) below
        the plane, and the translucency kt e^(-sigma d) C."""
        from vtkmodules.vtkRenderingCore import vtkColorTransferFunction
        # The plane z = -0.5: below it s > c.
        _, renderer, surface = phantom_renderer(mcvolume.vtkMCVolumePhantomSource.PLANE, 33, 0.5)
        surface.SetTransmission(0.6, 0.6, 0.6)
        surface.SetOpacity(0.25)
        scene = renderer.GetScene()
        view = camera((0, 0, 40), up=(0, 1, 0))
        view.ParallelProjectionOn()
        view.SetParallelScale(5.0)
        scene.SetCamera(view)
        scene.SetImageSize(6, 6)
        scene.GetEnvironment().SetConstantColor(2.0, 2.0, 2.0)
        settings = scene.GetSettings()
        for setter in ("SetDiffuseSamples", "SetSpecularSamples", "SetAmbientOcclusionRays",
                       "SetSubsurfacePrimarySamples"):
            getattr(settings, setter)(0)
        settings.SetCompositeWeight(settings.WEIGHT_OPACITY)
        sigma = 0.02
        settings.SetTransmittance(math.exp(-sigma))
        settings.TranslucencyOn()
        emission = vtkColorTransferFunction()
        emission.AddRGBPoint(-16.0, 0.5, 0.25, 0.0)
        settings.SetEmission(emission)
        renderer.Update()
        pd = renderer.GetOutput().GetPointData()
        d = 15.5  # from the plane to the bottom of the box
        epsilon = np.array([0.5, 0.25, 0.0])
        # In front of the plane: 16.5 units of emitter between the box top and the plane.
        front = epsilon * -math.expm1(-sigma * 16.5) / sigma
        behind = 0.75 * 0.6 * epsilon * -math.expm1(-sigma * d) / sigma
        np.testing.assert_allclose(vtk_to_numpy(pd.GetArray("emission")),
                                   np.tile(front + behind, (36, 1)), rtol=1e-5, atol=1e-7)
        np.testing.assert_allclose(vtk_to_numpy(pd.GetArray("translucency")),
                                   np.full((36, 3), 0.6 * math.exp(-sigma * d) * 2.0), rtol=1e-5)
        self.assertIn("translucency: runs", renderer.GetStatistics().GetPlanDescription())

    def test_bad_volume_is_a_vtk_error(self):
        image = vtkImageData()
        image.SetDimensions(4, 4, 4)
        image.SetSpacing(1.0, -1.0, 1.0)
        image.AllocateScalars(10, 1)  # VTK_FLOAT
        renderer = mcvolume.vtkMCVolumeReferenceRenderer()
        errors = []
        renderer.AddObserver(vtkCommand.ErrorEvent, lambda obj, event, *a: errors.append(event))
        renderer.GetExecutive().AddObserver(vtkCommand.ErrorEvent, lambda *a: None)
        # Observers of ErrorEvent with call data need the decorator; record through the plan.
        renderer.SetInputData(image)
        surface = mcvolume.vtkMCVolumeIsosurface()
        renderer.GetScene().AddIsosurface(surface)
        renderer.GetScene().SetCamera(camera((0, -10, 0)))
        renderer.GetScene().SetImageSize(8, 8)
        renderer.Update()
        self.assertTrue(errors, "a negative spacing must be reported")
        self.assertEqual(renderer.GetOutput().GetNumberOfPoints(), 0)

    @unittest.skipUnless(can_make_opengl_context(), "the GPU mapper needs an OpenGL context (xvfb-run)")
    def test_gpu_pipeline(self):
        from vtkmodules.vtkRenderingCore import vtkRenderWindow, vtkRenderer, vtkVolume
        phantom = mcvolume.vtkMCVolumePhantomSource()
        phantom.SetPhantom(mcvolume.vtkMCVolumePhantomSource.SPHERE)
        phantom.SetDimensions(32, 32, 32)
        mapper = mcvolume.vtkMCVolumeMapper()
        self.assertEqual(mapper.GetClassName(), "vtkOpenGLMCVolumeMapper")
        mapper.SetInputConnection(phantom.GetOutputPort())
        surface = mcvolume.vtkMCVolumeIsosurface()
        surface.SetValue(500.0)
        mapper.GetScene().AddIsosurface(surface)
        actor = vtkVolume()
        actor.SetMapper(mapper)
        renderer = vtkRenderer()
        renderer.AddVolume(actor)
        window = vtkRenderWindow()
        window.SetOffScreenRendering(1)
        window.SetSize(32, 32)
        window.AddRenderer(renderer)
        renderer.GetActiveCamera().SetPosition(0, -90, 0)
        renderer.GetActiveCamera().SetViewUp(0, 0, 1)
        window.Render()
        window.Render()
        self.assertEqual(mapper.GetStatistics().GetIterations(), 2)
        self.assertTrue(mapper.RenderLayers(renderer, actor, 2))
        pd = mapper.GetLayers().GetPointData()
        hit = vtk_to_numpy(pd.GetArray("hit.surface")) == 0
        self.assertGreater(hit.sum(), 100)
        radius = phantom.GetRadius() / math.sqrt(2.0)
        r = np.linalg.norm(vtk_to_numpy(pd.GetArray("hit.position"))[hit], axis=1)
        self.assertLess(np.abs(r - radius).max(), 0.05)
        self.assertTrue(np.all(np.isfinite(vtk_to_numpy(pd.GetArray("composite")))))

    def test_example_script(self):
        example = os.environ["MCV_PYTHON_EXAMPLE"]
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "ref.exr")
            result = subprocess.run([sys.executable, example, "--size", "48", "--out", out],
                                    capture_output=True, text=True, check=False)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn("wrote", result.stdout)
            self.assertGreater(os.path.getsize(out), 1000)


if __name__ == "__main__":
    unittest.main()
