"""Python over MPI (ctest runs it under mpirun -np 2 and 3): a pipeline hands the reference
renderer VTK's MPI controller (MPI started by mpi4py, as in any Python MPI program), split by
samples and by tiles; rank 0's output is the render one process makes of the same samples, within
float rounding (by tiles, exactly), and every rank reports the ranks and its share of the
samples."""
import sys

from mpi4py import MPI  # noqa: F401 (starts MPI; VTK's controller then uses it)
import numpy as np

import mcvolume
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkParallelMPI import vtkMPIController
from vtkmodules.vtkRenderingCore import vtkCamera


def renderer(controller, split):
    phantom = mcvolume.vtkMCVolumePhantomSource()
    phantom.SetPhantom(mcvolume.vtkMCVolumePhantomSource.SKIN_AND_BONE)
    phantom.SetDimensions(32, 32, 32)
    r = mcvolume.vtkMCVolumeReferenceRenderer()
    r.SetInputConnection(phantom.GetOutputPort())
    skin = mcvolume.vtkMCVolumeIsosurface()
    skin.SetValue(500.0)
    skin.SetTransmission(0.6, 0.6, 0.6)
    r.GetScene().AddIsosurface(skin)
    cam = vtkCamera()
    cam.SetPosition(20, -60, 15)
    cam.SetViewUp(0, 0, 1)
    r.GetScene().SetCamera(cam)
    r.GetScene().SetImageSize(24, 20)
    settings = r.GetScene().GetSettings()
    settings.SetIterations(5)
    settings.SetAdaptiveSampling(False)
    settings.SetDiffuseSamples(2)
    settings.SetAmbientOcclusionRays(2)
    settings.SetSubsurfacePrimarySamples(1)
    settings.SetSubsurfaceSecondarySamples(1)
    settings.SetDistributedSplit(split)
    r.SetController(controller)
    r.Update()
    return r


def main():
    controller = vtkMPIController()
    controller.Initialize()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    failures = []
    Settings = mcvolume.vtkMCVolumeRenderSettings
    for split, name, tolerance in ((Settings.SPLIT_SAMPLES, "samples", 2e-5),
                                   (Settings.SPLIT_TILES, "tiles", 0.0)):
        merged = renderer(controller, split)
        stats = merged.GetStatistics()
        if stats.GetRanks() != ranks or stats.GetIterations() != 5:
            failures.append("%s: ranks %d iterations %d"
                            % (name, stats.GetRanks(), stats.GetIterations()))
        if rank != 0:
            continue
        alone = renderer(None, split)
        total = sum(stats.GetSamplesOfRank(k) for k in range(ranks))
        if total != alone.GetStatistics().GetSamplesOfRank(0):
            failures.append("%s: the ranks drew %g samples, one process %g"
                            % (name, total, alone.GetStatistics().GetSamplesOfRank(0)))
        a, b = merged.GetOutput().GetPointData(), alone.GetOutput().GetPointData()
        for i in range(b.GetNumberOfArrays()):
            array = b.GetArrayName(i)
            want, got = vtk_to_numpy(b.GetArray(i)), vtk_to_numpy(a.GetArray(array))
            off = np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-3))
            if not off <= tolerance:
                failures.append("%s: %s differs by %g (relative)" % (name, array, off))
        print("python, %d ranks by %s: %d layers equal one process's; samples per rank %s"
              % (ranks, name, b.GetNumberOfArrays(),
                 [stats.GetSamplesOfRank(k) for k in range(ranks)]))
    status = 1 if failures else 0
    for f in failures:
        print("FAIL (rank %d): %s" % (rank, f))
    worst = np.zeros(1, dtype=np.int32)
    MPI.COMM_WORLD.Allreduce(np.array([status], dtype=np.int32), worst, op=MPI.MAX)
    controller.Finalize(1)
    return int(worst[0])


if __name__ == "__main__":
    sys.exit(main())
