"""The volume filter on two MPI ranks (run by CTest as
`scripts/kinvis-paraview mpiexec -n 2 pvbatch tests/paraview/ranks_check.py`; docs/paraview.md).

ParaView splits the image between the ranks; each simulates the particles of its piece, the budget
divided by the pieces' level-set areas. Checked on rank 0 against one kinvis simulation of the
whole image: the total count is the budget, the ids are unique, every particle lies on the level
set, the nearest-neighbour spacing and its spread match the single run, and the piece boundary
holds neither a gap nor more than twice its share of particles. Prints the measured values; exit code 1 on failure."""
import os
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import LoadPlugin, ResampleWithDataset, Wavelet
from vtkmodules.util import numpy_support
from vtkmodules.vtkParallelCore import vtkMultiProcessController

import kinvis

BUDGET, SEED, ISO, STEPS = 1500, 1, 160.0, 20

LoadPlugin(os.environ["KINVIS_PARAVIEW_PLUGIN"], ns=globals())
ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()
wavelet = Wavelet(WholeExtent=[-16, 16, -16, 16, -16, 16])
particles = KineticParticlesVolume(Input=wavelet, Particles=BUDGET, Seed=SEED, Isovalues=[ISO])  # noqa: F821
particles.UpdatePipeline(float(STEPS))
merged = servermanager.Fetch(particles)
points = numpy_support.vtk_to_numpy(merged.GetPoints().GetData())
ids = numpy_support.vtk_to_numpy(merged.GetPointData().GetArray("Id"))
probe = ResampleWithDataset(SourceDataArrays=wavelet, DestinationMesh=particles)
probe.UpdatePipeline(float(STEPS))
sampled = numpy_support.vtk_to_numpy(servermanager.Fetch(probe).GetPointData().GetArray("RTData"))

# The same budget on the whole image in one simulation.
# (VTK's wavelet source made here, on this rank, whole: the pipeline's is split between ranks.)
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource  # noqa: E402
source = vtkRTAnalyticSource()
source.SetWholeExtent(-16, 16, -16, 16, -16, 16)
source.Update()
whole = kinvis.Simulation(kinvis.interop.volume_from_vtk(source.GetOutput()), iso=ISO,
                          particles=BUDGET, seed=SEED)
whole.step(STEPS)
single = np.array(whole.positions)


def nearest(p):
    d = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2)
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1)


def near_seam(p, width=1.0):
    """Share of particles within `width` of z = 0, where ParaView cuts a 2-rank image in two."""
    return float(np.mean(np.abs(p[:, 2]) < width))


nn_split, nn_single = nearest(points), nearest(single)
measured = {
    "ranks": ranks,
    "count": len(points),
    "unique_ids": len(np.unique(ids)),
    "median_abs_value_minus_iso": float(np.median(np.abs(sampled - ISO))),
    "nn_distance_mean": (float(nn_split.mean()), float(nn_single.mean())),
    "nn_distance_cv": (float(nn_split.std() / nn_split.mean()), float(nn_single.std() / nn_single.mean())),
    "share_near_seam": (near_seam(points), near_seam(single)),
}
print("kinvis ranks check:", measured, flush=True)

failures = []
if ranks != 2:
    failures.append(f"expected 2 ranks, ran on {ranks}")
if len(points) != BUDGET:
    failures.append(f"{len(points)} particles, expected the budget {BUDGET}")
if len(np.unique(ids)) != len(ids):
    failures.append("particle ids repeat across ranks")
if not measured["median_abs_value_minus_iso"] < 6.0:
    failures.append("particles off the level set")
cv_split, cv_single = measured["nn_distance_cv"]
if abs(cv_split - cv_single) > 0.05:
    failures.append(f"nn_distance_cv {cv_split:.3f} against {cv_single:.3f} on one rank")
mean_split, mean_single = measured["nn_distance_mean"]
if abs(mean_split / mean_single - 1) > 0.1:
    failures.append(f"nn_distance_mean {mean_split:.3f} against {mean_single:.3f} on one rank")
# Particles do not move between ranks yet (docs/paraview.md): at a piece boundary they turn back
# as at the image's edge, and the strip beside it holds about 1.5 times its share here. The bound
# guards against worse (a boundary that traps particles, or one they never reach).
seam_split, seam_single = measured["share_near_seam"]
if not 0.5 * seam_single <= seam_split <= 2.0 * seam_single:
    failures.append(f"{seam_split:.3f} of the particles near the piece boundary, {seam_single:.3f} on one rank")
for f in failures:
    print("kinvis ranks check FAILED:", f, flush=True)
# On failure, exit at once with 1: mpiexec then ends the other rank (an exception would leave it
# waiting). On success the script ends normally, so that MPI is finalized and the exit code is 0.
if failures:
    sys.exit(1)
