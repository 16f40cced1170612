"""The picture ParaView composites from two ranks' particles (CTest paraview.two_ranks_image:
`xvfb-run -a scripts/kinvis-paraview mpiexec -n 2 pvbatch tests/paraview/ranks_image.py OUT_DIR`).

The volume filter's particles on the wavelet's level set 160 are drawn by ParaView from both ranks'
pieces, and beside them the particles of one kinvis simulation of the whole image. The camera looks
along x, so the plane z = 0 where the two ranks' pieces meet is the picture's middle row. Measured
on rank 0: how much of each row band the particles cover. The composited picture must show
particles from both pieces (both halves covered like the single run's), and the band along the cut
must be neither empty nor crowded (a seam): within a factor 2 of the picture's mean band. Writes
both pictures and prints the numbers; exit code 1 on failure."""
import os
import sys

import numpy as np
from paraview import simple
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util import numpy_support

import kinvis

BUDGET, SEED, ISO, STEPS, SIZE = 1500, 1, 160.0, 20, 400
out_dir = sys.argv[1] if len(sys.argv) > 1 else "."
simple.LoadPlugin(os.environ["KINVIS_PARAVIEW_PLUGIN"], ns=vars(simple))
wavelet = simple.Wavelet(WholeExtent=[-16, 16, -16, 16, -16, 16])
split = simple.KineticParticlesVolume(Input=wavelet, Particles=BUDGET, Seed=SEED, Isovalues=[ISO])

source = vtkRTAnalyticSource()
source.SetWholeExtent(-16, 16, -16, 16, -16, 16)
source.Update()
whole = kinvis.Simulation(kinvis.interop.volume_from_vtk(source.GetOutput()), iso=ISO, particles=BUDGET,
                          seed=SEED)
whole.step(STEPS)
# Through a file, which every rank's reader can read (data set on one rank's producer cannot be).
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter  # noqa: E402
single_path = os.path.join(out_dir, "one_rank.vtp")
writer = vtkXMLPolyDataWriter()
writer.SetFileName(single_path)
writer.SetInputData(kinvis.interop.particles_to_vtk(whole))
writer.Write()
single = simple.XMLPolyDataReader(FileName=[single_path])


def picture(proxy, name):
    view = simple.CreateView("RenderView")
    view.ViewSize = [SIZE, SIZE]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    view.ViewTime = float(STEPS)
    display = simple.Show(proxy, view)
    display.SetRepresentationType("Points")
    display.PointSize = 3
    display.AmbientColor = display.DiffuseColor = [0, 0, 0]
    display.ColorArrayName = [None, '']
    view.CameraPosition = [60, 0, 0]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 0, 1]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 17
    path = os.path.join(out_dir, name)
    simple.SaveScreenshot(path, view, ImageResolution=[SIZE, SIZE])
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    pixels = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(SIZE, SIZE, -1)
    return pixels[::-1, :, :3].mean(axis=2) < 128  # rows top-down; True where a particle is


def bands(covered, count=20):
    """Share of covered pixels in each of `count` horizontal bands, top to bottom."""
    return np.array([b.mean() for b in np.array_split(covered, count, axis=0)])


a, b = bands(picture(split, "two_ranks.png")), bands(picture(single, "one_rank.png"))
middle = len(a) // 2  # the band holding z = 0 (bands 9 and 10 meet there)
seam = a[middle - 1:middle + 1].mean()
inner = np.r_[a[2:middle - 1], a[middle + 1:-2]]  # away from the cut and the image's top and bottom
measured = {
    "coverage_two_ranks": float(a.mean()), "coverage_one_rank": float(b.mean()),
    "top_half": (float(a[:middle].mean()), float(b[:middle].mean())),
    "bottom_half": (float(a[middle:].mean()), float(b[middle:].mean())),
    "seam_band": float(seam), "other_bands_mean": float(inner.mean()),
}
print("kinvis ranks image:", measured, flush=True)
failures = []
for half in ("top_half", "bottom_half"):
    got, want = measured[half]
    if not 0.6 * want <= got <= 1.6 * want:
        failures.append(f"{half}: {got:.4f} of the pixels covered, {want:.4f} from one rank")
if not 0.5 * inner.mean() <= seam <= 2.0 * inner.mean():
    failures.append(f"the band along the cut is {seam:.4f} covered, the others {inner.mean():.4f}")
for f in failures:
    print("kinvis ranks image FAILED:", f, flush=True)
if failures:
    sys.exit(1)  # at once, so that mpiexec ends the other rank
