"""Run by the ParaView GUI under Xvfb (tests/paraview/gui_check.sh), loading the plugin one of two
ways (KINVIS_GUI_CHECK_LOAD):
- "startup": the GUI loaded it at start-up from PV_PLUGIN_PATH;
- "manager": the GUI started without it, and this script loads it as Tools > Manage Plugins >
  Load New does for a local plugin: vtkSMPluginManager::LoadLocalPlugin on the plugin's file. The
  plugin is then listed as loaded, which is what the Plugin Manager dialog shows.
Either way the three filters are then in the GUI's filter definitions and the surface filter runs
there. Writes the particle count to the file named by KINVIS_GUI_CHECK_OUT; the GUI exits 0 either
way, so the shell script checks that."""
import os

from paraview import servermanager, simple

FILTERS = ("KinvisParticlesSurface", "KinvisParticlesVolume", "KinvisPrincipalCurvature")


def defined(name):
    return servermanager.ProxyManager().GetPrototypeProxy("filters", name) is not None


if os.environ["KINVIS_GUI_CHECK_LOAD"] == "manager":
    plugin = os.environ["KINVIS_PARAVIEW_PLUGIN"]
    assert not any(defined(name) for name in FILTERS), "the plugin was loaded before the Plugin Manager's call"
    plugins = servermanager.vtkSMProxyManager.GetProxyManager().GetPluginManager()
    assert plugins.LoadLocalPlugin(plugin), "LoadLocalPlugin refused " + plugin
    listed = plugins.GetLocalInformation()
    loaded = [listed.GetPluginFileName(i) for i in range(listed.GetNumberOfPlugins()) if listed.GetPluginLoaded(i)]
    assert os.path.realpath(plugin) in map(os.path.realpath, loaded), loaded
simple._add_functions(globals())  # the filters the plugin added, as paraview.simple names them
for name in FILTERS:
    assert defined(name), name
particles = KineticParticlesSurface(Input=simple.Triangulate(Input=simple.Sphere()), Particles=300)  # noqa: F821
particles.UpdatePipeline(3.0)
with open(os.environ["KINVIS_GUI_CHECK_OUT"], "w") as out:
    out.write("%d\n" % particles.GetDataInformation().GetNumberOfPoints())
