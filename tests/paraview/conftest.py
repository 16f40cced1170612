"""The kinvis ParaView plugin, loaded once per test session (scripts/kinvis-paraview names it)."""
import os

import numpy as np
import pytest
from paraview import servermanager
from paraview import simple


@pytest.fixture(scope="session")
def pv():
    """paraview.simple with the kinvis filters loaded into it."""
    simple.LoadPlugin(os.environ["KINVIS_PARAVIEW_PLUGIN"], ns=vars(simple))
    return simple


def fetch(proxy, time):
    """The filter's output at `time`, on this process."""
    proxy.UpdatePipeline(time)
    return servermanager.Fetch(proxy)


def arrays(data):
    """Point coordinates and every point array of a vtkPolyData, as NumPy arrays, rows by Id."""
    from vtkmodules.util import numpy_support
    points = numpy_support.vtk_to_numpy(data.GetPoints().GetData())
    pd = data.GetPointData()
    out = {pd.GetArrayName(i): numpy_support.vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
    order = np.argsort(out["Id"])
    out = {k: v[order] for k, v in out.items()}
    out["points"] = points[order]
    return out
