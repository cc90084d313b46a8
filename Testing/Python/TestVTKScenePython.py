"""The mapper in a VTK scene from Python, as Examples/Python/vtk_scene.py builds it: CThead
between PBR meshes over a gradient background under the renderer's image-based lighting. The
example runs at 128 x 128 for two frames; its PNG must keep the gradient background in the
upper corners (the environment is not shown by default) and show the lit volume in the middle. Skipped (125) without ../shared/data."""
import os
import subprocess
import sys
import tempfile
import unittest

from vtkmodules.vtkIOImage import vtkPNGReader

EXAMPLE = os.environ["MCV_VTK_SCENE_EXAMPLE"]
DATA = os.environ["MCV_DATA_DIR"]


def pixel(image, x, y):
    return [image.GetScalarComponentAsDouble(x, y, 0, c) for c in range(3)]


class VTKScene(unittest.TestCase):
    def test_the_example_draws_the_scene(self):
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "scene.png")
            run = subprocess.run([sys.executable, EXAMPLE, "--data", DATA, "--size", "128",
                                  "--frames", "2", "--out", out],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            self.assertEqual(run.returncode, 0, run.stdout)
            self.assertIn("wrote", run.stdout)
            png = vtkPNGReader()
            png.SetFileName(out)
            png.Update()
            image = png.GetOutput()
        self.assertEqual(image.GetDimensions()[:2], (128, 128))
        # The upper corners show the renderer's vertical gradient, not the probe: the same
        # colour left and right, grey-blue (the sunset probe is orange), and another colour
        # lower down the same edge.
        left, right, lower = pixel(image, 1, 126), pixel(image, 126, 126), pixel(image, 1, 100)
        for c in range(3):
            self.assertAlmostEqual(left[c], right[c], delta=2, msg="corners %s %s" % (left, right))
        self.assertGreater(left[2], left[0] + 5, "corner %s" % left)
        self.assertGreater(sum(abs(a - b) for a, b in zip(left, lower)), 3,
                           "no gradient: %s and %s" % (left, lower))
        # The volume in the middle is lit: the environment reaches it.
        middle = pixel(image, 64, 64)
        self.assertGreater(sum(middle), 60, "middle %s" % middle)

if __name__ == "__main__":
    if not os.path.exists(os.path.join(DATA, "volumes", "CThead.mhd")):
        print("CThead missing from " + DATA)
        sys.exit(125)
    unittest.main()
