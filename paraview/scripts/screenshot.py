"""Makes docs/paraview.png: kinvis particles on a torus-like surface in ParaView, the paper's look
(scripts/kinvis-paraview pvpython --force-offscreen-rendering paraview/scripts/screenshot.py OUT.png)."""
import os
import sys

from paraview import simple

from kinvis_look import show_particles  # noqa: E402  (paraview/python, on PYTHONPATH)

simple.LoadPlugin(os.environ["KINVIS_PARAVIEW_PLUGIN"], ns=vars(simple))
out = sys.argv[1] if len(sys.argv) > 1 else "paraview.png"
surface = simple.Superquadric(Toroidal=1, ThetaResolution=128, PhiResolution=64, Thickness=0.45)
surface_tri = simple.Triangulate(Input=surface)
particles = simple.KineticParticlesSurface(Input=surface_tri, Particles=6000, Seed=1)
view = simple.CreateView("RenderView")
view.ViewSize = [900, 600]
view.UseColorPaletteForBackground = 0
view.Background = [1, 1, 1]
view.OrientationAxesVisibility = 0
shape = simple.Show(surface_tri, view)
shape.DiffuseColor = [0.75, 0.75, 0.78]
view.ViewTime = 120.0
particles.UpdatePipeline(120.0)
view.CameraPosition = [0.0, 1.7, 3.2]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
simple.ResetCamera(view)
view.CameraParallelScale = 0.6
simple.GetActiveCamera().Dolly(1.15)
show_particles(particles, view, size_fraction=0.0045)
simple.SaveScreenshot(out, view, ImageResolution=[900, 600])
print("wrote", out)
