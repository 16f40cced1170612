"""The volume filter on two MPI ranks (run by CTest as
`scripts/kinvis-paraview mpiexec -n 2 pvbatch tests/paraview/ranks_check.py`; docs/paraview.md).

ParaView splits the image between the ranks (z <= 0 and z >= 0) and hands each its piece with ghost
layers; each simulates the particles of the cells it owns, the budget divided by the pieces'
level-set areas. Checked on rank 0 against kinvis simulations of the whole image: the total count
is the budget, the ids are unique, each rank's particles lie in its own half, every particle lies
on the level set, nn_distance_cv, pcd_alignment and direction_consistency (DESIGN.md's definitions)
are within 0.05 of single runs' (the mean of five seeds), the mean spacing within 2 %, and the
piece boundary holds neither a gap nor more than twice its share of particles. Prints the measured
values; exit code 1 on failure."""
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
point_data = merged.GetPointData()
ids, directions, principal, anisotropy = (numpy_support.vtk_to_numpy(point_data.GetArray(name)) for name in
                                           ("Id", "Direction", "PrincipalDirection", "Anisotropy"))
probe = ResampleWithDataset(SourceDataArrays=wavelet, DestinationMesh=particles)
probe.UpdatePipeline(float(STEPS))
sampled = numpy_support.vtk_to_numpy(servermanager.Fetch(probe).GetPointData().GetArray("RTData"))

# The same budget on the whole image in one simulation.
# (VTK's wavelet source made here, on this rank, whole: the pipeline's is split between ranks.)
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource  # noqa: E402
source = vtkRTAnalyticSource()
source.SetWholeExtent(-16, 16, -16, 16, -16, 16)
source.Update()
volume = kinvis.interop.volume_from_vtk(source.GetOutput())
whole = kinvis.Simulation(volume, iso=ISO, particles=BUDGET, seed=SEED)
whole.step(STEPS)
single = np.array(whole.positions)


def values_at(p):
    """The wavelet's samples interpolated (trilinear, as ResampleWithDataset does) at points p."""
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkFiltersCore import vtkProbeFilter
    where = vtkPoints()
    where.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(p, dtype=np.float64), deep=1))
    poly = vtkPolyData()
    poly.SetPoints(where)
    probe_filter = vtkProbeFilter()
    probe_filter.SetInputData(poly)
    probe_filter.SetSourceData(source.GetOutput())
    probe_filter.Update()
    return numpy_support.vtk_to_numpy(probe_filter.GetOutput().GetPointData().GetArray("RTData"))


def nearest(p):
    d = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2)
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1)


def pcd_alignment(d, c, anisotropy):
    """DESIGN.md: mean |d . c| over particles whose anisotropy > 0.2."""
    keep = anisotropy > 0.2
    return float(np.mean(np.abs(np.einsum("ij,ij->i", d[keep], c[keep]))))


def direction_consistency(p, d, radius):
    """DESIGN.md: mean over particles with a neighbour within `radius` of d . F/|F|, F the sum of
    the neighbours' directions weighted by 1 - distance/radius."""
    distance = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2)
    weight = np.clip(1 - distance / radius, 0, None)
    np.fill_diagonal(weight, 0)
    f = weight @ d
    norm = np.linalg.norm(f, axis=1)
    has = norm > 0
    return float(np.mean(np.einsum("ij,ij->i", d[has], f[has]) / norm[has]))


def near_seam(p, width=1.0):
    """Share of particles within `width` of z = 0, where ParaView cuts a 2-rank image in two."""
    return float(np.mean(np.abs(p[:, 2]) < width))


nn_split, nn_single = nearest(points), nearest(single)
radius = whole.metrics()["flock_radius"] * whole.spacing  # world units, the single run's


def spacing_cv(p):
    nn = nearest(p)
    return float(nn.std() / nn.mean())


def shape_metrics(p, d, c, anisotropy):
    return {"nn_distance_cv": spacing_cv(p), "pcd_alignment": pcd_alignment(d, c, anisotropy),
            "direction_consistency": direction_consistency(p, d, radius)}


# One rank's values vary with the seed (direction_consistency by 0.06 at 20 steps here), so the
# two-rank run is compared with the mean of five single runs.
singles = []
for seed in range(SEED, SEED + 5):
    run = kinvis.Simulation(volume, iso=ISO, particles=BUDGET, seed=seed)
    run.step(STEPS)
    singles.append(shape_metrics(np.array(run.positions), np.array(run.directions),
                                 np.array(run.principal_directions), np.array(run.anisotropies)))
split_metrics = shape_metrics(points, directions, principal, anisotropy)
measured = {
    "ranks": ranks,
    "count": len(points),
    "unique_ids": len(np.unique(ids)),
    # ids are id x ranks + rank: rank 0 owns z <= 0, rank 1 z >= 0 (world units).
    "z_range_per_rank": [(float(points[ids % ranks == r, 2].min()), float(points[ids % ranks == r, 2].max()))
                         for r in range(ranks)],
    "median_abs_value_minus_iso": float(np.median(np.abs(sampled - ISO))),
    # Every particle, against the one-rank run's worst: the same tolerance as on one machine.
    "max_abs_value_minus_iso": (float(np.abs(values_at(points) - ISO).max()),
                                float(np.abs(values_at(single) - ISO).max())),
    "nn_distance_mean": (float(nn_split.mean()), float(nn_single.mean())),
    "share_near_seam": (near_seam(points), near_seam(single)),
}
for metric in ("nn_distance_cv", "pcd_alignment", "direction_consistency"):
    values = [m[metric] for m in singles]
    measured[metric] = (split_metrics[metric], float(np.mean(values)), (float(min(values)), float(max(values))))
print("kinvis ranks check:", measured, flush=True)

failures = []
if ranks != 2:
    failures.append(f"expected 2 ranks, ran on {ranks}")
if len(points) != BUDGET:
    failures.append(f"{len(points)} particles, expected the budget {BUDGET}")
if len(np.unique(ids)) != len(ids):
    failures.append("particle ids repeat across ranks")
if ranks == 2:
    (_, top0), (bottom1, _) = measured["z_range_per_rank"]
    if top0 > 1e-4 or bottom1 < -1e-4:
        failures.append(f"a rank's particles left the half it owns: rank 0 up to z {top0:.4f}, rank 1 down to {bottom1:.4f}")
if not measured["median_abs_value_minus_iso"] < 6.0:
    failures.append("particles off the level set")
split_worst, single_worst = measured["max_abs_value_minus_iso"]
if not split_worst <= 1.5 * single_worst + 1.0:
    failures.append(f"a particle {split_worst:.2f} off the level set, against {single_worst:.2f} at worst on one rank")
for metric in ("nn_distance_cv", "pcd_alignment", "direction_consistency"):
    split_value, single_mean, _ = measured[metric]
    if abs(split_value - single_mean) > 0.05:
        failures.append(f"{metric} {split_value:.3f} against {single_mean:.3f} on one rank (mean of 5 seeds)")
mean_split, mean_single = measured["nn_distance_mean"]
if abs(mean_split / mean_single - 1) > 0.02:
    failures.append(f"nn_distance_mean {mean_split:.3f} against {mean_single:.3f} on one rank")
# Particles do not move between ranks yet (docs/paraview.md): at the boundary of the region a rank
# owns they turn back as at the image's edge, and the rules (which see no neighbours across it)
# gather them there: the strip beside it holds about 1.5 times its share here, with or without
# ghost layers; with the rules off it holds its share. The bound guards against worse (a boundary
# that traps particles, or one they never reach).
seam_split, seam_single = measured["share_near_seam"]
if not 0.5 * seam_single <= seam_split <= 2.0 * seam_single:
    failures.append(f"{seam_split:.3f} of the particles near the piece boundary, {seam_single:.3f} on one rank")
for f in failures:
    print("kinvis ranks check FAILED:", f, flush=True)
# On failure, exit at once with 1: mpiexec then ends the other rank (an exception would leave it
# waiting). On success the script ends normally, so that MPI is finalized and the exit code is 0.
if failures:
    sys.exit(1)
