"""Python start-up shim for ParaView 5.11 on Python 3.11 (docs/paraview.md): ParaView's Python
algorithm module still imports inspect.getargspec, which Python 3.11 removed. pvpython and pvbatch
find this file on PYTHONPATH (scripts/kinvis-paraview sets it) on every MPI rank, before any plugin
loads, so LoadPlugin of the kinvis filters works everywhere."""
import collections
import inspect

if not hasattr(inspect, "getargspec"):
    _ArgSpec = collections.namedtuple("ArgSpec", "args varargs keywords defaults")

    def _getargspec(func):
        spec = inspect.getfullargspec(func)
        return _ArgSpec(spec.args, spec.varargs, spec.varkw, spec.defaults)

    inspect.getargspec = _getargspec
