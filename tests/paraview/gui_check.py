"""Run by the ParaView GUI under Xvfb (tests/paraview/gui_check.sh): the plugin that the GUI loaded
at start-up from PV_PLUGIN_PATH (as the Plugin Manager loads a plugin) has put the three filters
in the GUI's filter list, and the surface filter runs there. Writes the particle count to the file
named by KINVIS_GUI_CHECK_OUT; the GUI exits 0 either way, so the shell script checks that."""
import os

from paraview import servermanager, simple

simple._add_functions(globals())  # the filters the start-up plugins added, as paraview.simple names them
for name in ("KinvisParticlesSurface", "KinvisParticlesVolume", "KinvisPrincipalCurvature"):
    assert servermanager.ProxyManager().GetPrototypeProxy("filters", name) is not None, name
particles = KineticParticlesSurface(Input=simple.Triangulate(Input=simple.Sphere()), Particles=300)  # noqa: F821
particles.UpdatePipeline(3.0)
with open(os.environ["KINVIS_GUI_CHECK_OUT"], "w") as out:
    out.write("%d\n" % particles.GetDataInformation().GetNumberOfPoints())
