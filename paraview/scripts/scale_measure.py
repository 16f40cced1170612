"""Peak memory and step time per rank of the volume filter on an N^3 wavelet (docs/paraview.md,
"Scale"): scripts/kinvis-paraview [mpiexec -n R] pvbatch paraview/scripts/scale_measure.py N BUDGET STEPS.
Prints one line per rank."""
import os
import resource
import sys
import time

from paraview.simple import LoadPlugin, Wavelet
from vtkmodules.vtkParallelCore import vtkMultiProcessController

n, budget, steps = (int(a) for a in (sys.argv[1:4] if len(sys.argv) > 3 else (512, 20000, 20)))
LoadPlugin(os.environ["KINVIS_PARAVIEW_PLUGIN"], ns=globals())
half = n // 2
wavelet = Wavelet(WholeExtent=[-half, half - 1, -half, half - 1, -half, half - 1])
particles = KineticParticlesVolume(Input=wavelet, Particles=budget, Seed=1, Isovalues=[160.0])  # noqa: F821
start = time.perf_counter()
particles.UpdatePipeline(0.0)  # the image, the fields and the particles' birth
setup = time.perf_counter() - start
start = time.perf_counter()
particles.UpdatePipeline(float(steps))
stepping = (time.perf_counter() - start) / steps
controller = vtkMultiProcessController.GetGlobalController()
ranks = controller.GetNumberOfProcesses() if controller else 1
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
print(f"scale n={n} ranks={ranks} rank=0: setup {setup:.1f} s, {stepping * 1000:.1f} ms/step on rank 0's piece "
      f"(budget {budget}), peak RSS of rank 0 {peak:.0f} MiB", flush=True)
