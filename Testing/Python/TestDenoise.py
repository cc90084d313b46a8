"""Denoising (Open Image Denoise through mcvolume.denoise and mcvolume-denoise): the denoised
composite of a 2-iteration render of the main job's scene is closer to a converged render than the
raw one, without shifting the object's mean; the Python API adds the documented layers and names a
missing guide layer; the tools fail clearly on bad input and without OIDN. Run by the Python that
has pyoidn (MCV_DENOISE_PYTHON)."""
import os
import subprocess
import tempfile
import unittest

import numpy as np

import mcvolume
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkImageData

RENDER = os.environ["MCV_RENDER"]
DENOISER = os.path.join(os.path.dirname(RENDER), "mcvolume-denoise")


def read(path):
    reader = mcvolume.vtkMCVolumeEXRReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def plane(image, name):
    array = image.GetPointData().GetArray(name)
    return None if array is None else vtk_to_numpy(array).astype(np.float64).reshape(image.GetNumberOfPoints(), -1)


class Denoise(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.TemporaryDirectory()
        cls.raw = os.path.join(cls.work.name, "raw.exr")
        cls.converged = os.path.join(cls.work.name, "converged.exr")
        common = [RENDER, "--quiet", "--renderer", "reference", "--size", "128x128", "--png", "none"]
        subprocess.run(common + ["--spp", "2", "--seed", "1", "--denoise", "on", "--output", cls.raw,
                                 "--report", cls.raw + ".json"], check=True)
        subprocess.run(common + ["--spp", "48", "--seed", "7", "--denoise", "off",
                                 "--output", cls.converged], check=True)

    @classmethod
    def tearDownClass(cls):
        cls.work.cleanup()

    def test_denoised_is_closer_to_the_converged_render_without_bias(self):
        raw, ref = read(self.raw), read(self.converged)
        hit = (plane(raw, "hit.surface")[:, 0] >= 0) & (plane(ref, "hit.surface")[:, 0] >= 0)
        self.assertGreater(hit.sum(), 4000)
        noisy = plane(raw, "composite")[hit, :3]
        clean = plane(raw, "composite.denoised")[hit, :3]
        truth = plane(ref, "composite")[hit, :3]
        self.assertTrue(np.all(np.isfinite(clean)))
        rmse = lambda x: float(np.sqrt(np.mean((x - truth) ** 2)))
        print("composite RMSE: raw %.4f, denoised %.4f; mean raw %.4f denoised %.4f converged %.4f"
              % (rmse(noisy), rmse(clean), noisy.mean(), clean.mean(), truth.mean()))
        # The converged render keeps some noise of its own (about a third of the raw error), so the
        # measured gain is below the true one.
        self.assertLess(rmse(clean), 0.7 * rmse(noisy))
        self.assertLess(abs(clean.mean() - truth.mean()), 0.01 * truth.mean())
        # The alpha channel is the composite's own; the raw layers are untouched.
        np.testing.assert_array_equal(plane(raw, "composite.denoised")[:, 3], plane(raw, "composite")[:, 3])
        self.assertEqual(plane(raw, "beauty.denoised").shape[1], 3)

    def test_the_report_records_the_denoiser(self):
        import json
        with open(self.raw + ".json") as f:
            report = json.load(f)
        self.assertIn("composite.denoised", report["denoised"]["layers"])
        self.assertGreater(report["denoised"]["seconds"], 0.0)

    def test_python_api_adds_layers_and_names_a_missing_guide(self):
        layers = read(self.converged)
        out = mcvolume.denoise(layers, quality="fast")
        self.assertIsNotNone(out.GetPointData().GetArray("composite.denoised"))
        self.assertIsNone(layers.GetPointData().GetArray("composite.denoised"), "the input is left as it was")
        bare = vtkImageData()
        bare.ShallowCopy(layers)
        bare.GetPointData().RemoveArray("albedo")
        with self.assertRaisesRegex(ValueError, "'albedo'"):
            mcvolume.denoise(bare)
        with self.assertRaisesRegex(ValueError, "quality"):
            mcvolume.denoise(layers, quality="best")
        # A plan without specular still gets its beauty denoised (the diffuse it has).
        diffuse_only = vtkImageData()
        diffuse_only.ShallowCopy(layers)
        diffuse_only.GetPointData().RemoveArray("beauty.specular")
        self.assertIsNotNone(mcvolume.denoise(diffuse_only, quality="fast").GetPointData().GetArray("beauty.denoised"))

    def test_tools_fail_clearly(self):
        out = os.path.join(self.work.name, "out.exr")
        done = subprocess.run([DENOISER, os.path.join(self.work.name, "nope.exr"), out], capture_output=True, text=True)
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("cannot read", done.stderr)
        bogus = os.path.join(self.work.name, "bogus.exr")
        with open(bogus, "w") as f:
            f.write("not an exr")
        done = subprocess.run([DENOISER, bogus, out], capture_output=True, text=True)
        self.assertEqual(done.returncode, 2, done.stderr)
        self.assertIn("not an mcvolume-render EXR", done.stderr)
        self.assertFalse(os.path.exists(out))
        # Without OIDN (Debian's Python has no pyoidn), --denoise on is an error naming it.
        env = dict(os.environ, MCVOLUME_PYTHON="/usr/bin/python3")
        done = subprocess.run([RENDER, "--quiet", "--size", "8x8", "--spp", "1", "--denoise", "on",
                               "--output", out], capture_output=True, text=True, env=env)
        self.assertEqual(done.returncode, 2, done.stderr)
        self.assertIn("Open Image Denoise is not installed", done.stderr)
        self.assertFalse(os.path.exists(out))
        # By default the built-in scene is denoised only where OIDN is: without it, the render
        # is written as it is, with no denoised layer and no complaint.
        done = subprocess.run([RENDER, "--quiet", "--size", "8x8", "--spp", "1", "--output", out,
                               "--png", "none"], capture_output=True, text=True, env=env)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stderr, "")
        self.assertIsNone(read(out).GetPointData().GetArray("composite.denoised"))


if __name__ == "__main__":
    unittest.main()
