"""kinvis in ParaView: kinetic visualization filters (docs/paraview.md).

Load in pvpython or pvbatch with LoadPlugin("paraview/plugins/kinvis_filters.py", ns=globals()), or in the
GUI through Tools > Manage Plugins > Load New; start ParaView through scripts/kinvis-paraview so
that the kinvis package and the start-up shim are found. Three filters:

- Kinetic Particles (Surface): particles flowing over a triangle surface (vtkPolyData).
- Kinetic Particles (Volume): particles on level sets of an image's point scalars (vtkImageData).
- Principal Curvature: k1, k2 and the first principal direction as point arrays of a surface.

The particle filters are thin: they call the kinvis Python package, which calls the same library
as the command line. Their properties come from the library's own tables (rule parameters with
their ranges and defaults), so a new rule parameter shows up here with nothing written twice.

Time: the particle filters advertise time steps 0, 1, ..., Steps; the animation time is the step
count. A later time steps on from the state kept; an earlier one (or any property change) starts
again and re-simulates, so one seed gives one output for one time, whatever the order of requests.
"""
import numpy as np
from paraview.util.vtkAlgorithm import VTKPythonAlgorithmBase, smdomain, smhint, smproperty, smproxy
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPolyData
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline

import kinvis
from kinvis import interop

_TIME_STEPS = vtkStreamingDemandDrivenPipeline.TIME_STEPS()
_TIME_RANGE = vtkStreamingDemandDrivenPipeline.TIME_RANGE()
_UPDATE_TIME = vtkStreamingDemandDrivenPipeline.UPDATE_TIME_STEP()


class _ParticleFilter(VTKPythonAlgorithmBase):
    """What both particle filters share: the simulation's properties, time and the state kept."""

    def __init__(self, input_type):
        super().__init__(nInputPorts=1, nOutputPorts=1, inputType=input_type, outputType="vtkPolyData")
        self._particles = self.default_particles  # set with the properties (_simulation_properties)
        self._seed = 1
        self._speed = 0.0
        self._steps = 300
        self._enabled = {name: rule["enabled"] for name, rule in kinvis.rule_parameters().items()}
        self._parameters = {}
        self._simulation = None
        self._made_for = None  # what the kept simulation was made from

    # -- state -------------------------------------------------------------------------------

    def _settings(self):
        """The simulation's keyword arguments."""
        keywords = dict(particles=self._particles, seed=self._seed,
                        rules=[name for name, on in self._enabled.items() if on],
                        parameters=dict(self._parameters))
        if self._speed > 0:
            keywords["speed"] = self._speed
        return keywords

    def _input(self, input_info):
        """The input data object."""
        raise NotImplementedError

    def _source(self, data):
        """The kinvis.Mesh or kinvis.Volume of the input data."""
        raise NotImplementedError

    def _extra(self, data, input_info, ranks):
        """Keywords of this kind of input (level sets of a volume, a rank's piece of it)."""
        return {}

    def _changed(self):
        self._made_for = None
        self.Modified()

    def RequestInformation(self, request, in_info, out_info):
        info = out_info.GetInformationObject(0)
        steps = [float(s) for s in range(self._steps + 1)]
        info.Remove(_TIME_STEPS)
        info.Set(_TIME_STEPS, steps, len(steps))
        info.Set(_TIME_RANGE, [steps[0], steps[-1]], 2)
        return 1

    def RequestData(self, request, in_info, out_info):
        info = out_info.GetInformationObject(0)
        time = info.Get(_UPDATE_TIME) if info.Has(_UPDATE_TIME) else 0.0
        step = max(0, min(self._steps, int(round(time))))
        data = self._input(in_info[0])
        keywords = self._settings()
        ranks = _ranks()
        keywords.update(self._extra(data, in_info[0].GetInformationObject(0), ranks))
        made_for = (data.GetMTime(), repr(sorted(keywords.items())))
        restart = (self._made_for != made_for or
                   (self._simulation is not None and step < self._simulation.step_count))
        if ranks is not None:  # every rank restarts together: the budget split is collective
            restart = _any_rank(ranks, restart)
        if restart:
            source = self._source(data)
            if ranks is None:
                self._simulation = kinvis.Simulation(source, **keywords)
            else:
                keywords["seed"] += 7919 * ranks.GetLocalProcessId()
                self._simulation = _share_of_budget(ranks, source, keywords)
            self._made_for = made_for
        output = vtkPolyData.GetData(out_info, 0)
        if self._simulation is None:  # a piece with none of the level sets in it
            output.Initialize()
            return 1
        self._simulation.step(step - self._simulation.step_count)
        output.ShallowCopy(interop.particles_to_vtk(self._simulation))
        if ranks is not None:  # ids unique over all ranks: id x ranks + rank
            ids = numpy_support.vtk_to_numpy(output.GetPointData().GetArray("Id"))
            ids *= ranks.GetNumberOfProcesses()
            ids += ranks.GetLocalProcessId()
        return 1

    # -- properties shared by both filters (added to each class by _with_simulation_properties) --

    def _set(self, attribute, value):
        """Sets a simulation setting; a change makes the next request start again."""
        if getattr(self, attribute) != value:
            setattr(self, attribute, value)
            self._changed()

    def SetParticles(self, value):
        self._set("_particles", int(value))

    def SetSeed(self, value):
        self._set("_seed", int(value))

    def SetSpeed(self, value):
        self._set("_speed", float(value))

    def SetSteps(self, value):
        if value != self._steps:
            self._steps = int(value)
            self.Modified()

    def _set_rule(self, rule, on):
        self._set("_enabled", dict(self._enabled, **{rule: bool(on)}))

    def _set_parameter(self, key, value):
        self._set("_parameters", dict(self._parameters, **{key: float(value)}))


def _ranks():
    """ParaView's multiprocess controller when this runs on more than one MPI rank, else None."""
    from vtkmodules.vtkParallelCore import vtkMultiProcessController
    controller = vtkMultiProcessController.GetGlobalController()
    if controller is None or controller.GetNumberOfProcesses() < 2:
        return None
    return controller


def _all_gather(controller, value):
    """Every rank's `value` (a float), in rank order, on every rank."""
    from vtkmodules.vtkCommonCore import vtkDoubleArray
    send, received = vtkDoubleArray(), vtkDoubleArray()
    send.InsertNextValue(float(value))
    controller.AllGather(send, received)
    return [received.GetValue(i) for i in range(received.GetNumberOfTuples())]


def _any_rank(controller, flag):
    return max(_all_gather(controller, 1.0 if flag else 0.0)) > 0


def _share_of_budget(controller, source, keywords):
    """This rank's simulation, with its share of the budget: the budget divided by each piece's
    level-set area (largest remainders, so the ranks' counts add up to the budget exactly). None
    where the piece gets no particles. The piece's fields are computed once: the one-particle probe
    that measures the area hands its input to the real simulation."""
    try:
        probe = kinvis.Simulation(source, **dict(keywords, particles=1))
        area = probe.spacing ** 2  # spacing = sqrt(area / particles)
    except ValueError:  # no level set in this piece
        probe, area = None, 0.0
    areas = np.array(_all_gather(controller, area))
    budget = keywords["particles"]
    if areas.sum() <= 0:
        return None
    exact = budget * areas / areas.sum()
    counts = np.floor(exact).astype(int)
    left = budget - counts.sum()
    counts[np.argsort(-(exact - counts), kind="stable")[:left]] += 1
    count = int(counts[controller.GetLocalProcessId()])
    return probe.with_particles(count) if count > 0 else None


def _owned_box(image):
    """The world box (lo, hi) of the cells a piece of an image owns (its cells that are not ghost
    cells), or None when the piece has no ghost cells or owns none."""
    ghosts = image.GetCellGhostArray()
    if ghosts is None:
        return None
    dims = [max(n - 1, 1) for n in image.GetDimensions()]
    owned = numpy_support.vtk_to_numpy(ghosts).reshape(dims[::-1]) == 0  # cells, (z, y, x)
    # The owned cells form a box: its cell range along each axis, from the axis' projection (no
    # index list of every cell, which would be 24 bytes a cell).
    cells = [np.flatnonzero(owned.any(axis=tuple(b for b in range(3) if b != 2 - a))) for a in range(3)]
    if any(len(c) == 0 for c in cells):
        return None
    extent, origin, spacing = image.GetExtent(), image.GetOrigin(), image.GetSpacing()
    def world(index, a):
        return origin[a] + (extent[2 * a] + min(int(index), extent[2 * a + 1] - extent[2 * a])) * spacing[a]
    return (tuple(world(cells[a][0], a) for a in range(3)),  # the lower point of the first cell
            tuple(world(cells[a][-1] + 1, a) for a in range(3)))  # the upper point of the last


def _whole_diagonal(image, input_info):
    """Length of the whole image's diagonal (all pieces), world units."""
    whole = input_info.Get(vtkStreamingDemandDrivenPipeline.WHOLE_EXTENT())
    spacing = image.GetSpacing()
    return float(np.linalg.norm([(whole[2 * a + 1] - whole[2 * a]) * spacing[a] for a in range(3)]))


def _label(text):
    return text.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;").replace(">", "&gt;")


def _named(function, name):
    """function, renamed: a property's command is its function's name when decorated."""
    function.__name__ = function.__qualname__ = name
    return function


def _setter(method):
    """A new function object calling `method`, with its name (each class's property needs its
    own, as the decorators keep their XML on the function)."""
    def call(self, value):
        return method(self, value)
    return _named(call, method.__name__)


def _bound(method, key, name):
    """A one-value setter `name` calling method(self, key, value)."""
    def call(self, value):
        return method(self, key, value)
    return _named(call, name)


def _doc(text):
    return smhint.xml(f"<Documentation>{_label(text)}</Documentation>")


def _with_simulation_properties(cls, particles):
    """Adds the simulation's properties to a particle filter class: budget, seed, speed, time
    steps, and from kinvis.rule_parameters() a switch per rule and every rule parameter with its
    range and default, grouped by rule in the panel."""
    def add(name, function):
        setattr(cls, name, function)

    cls.default_particles = particles

    add("SetParticles", smproperty.intvector(name="Particles", default_values=particles)(
        smdomain.intrange(min=1, max=2000000)(_doc(
            "Particle budget: the count stays constant (Sec. IV-F).")(_setter(_ParticleFilter.SetParticles)))))
    add("SetSeed", smproperty.intvector(name="Seed", default_values=1)(
        _doc("Random seed: the same seed gives the same particles at the same time.")(
            _setter(_ParticleFilter.SetSeed))))
    add("SetSpeed", smproperty.doublevector(name="Speed", default_values=0.0)(
        smdomain.doublerange(min=0.0, max=1.0)(_doc(
            "World units per step; 0 = 0.2 % of the bounding box diagonal.")(_setter(_ParticleFilter.SetSpeed)))))
    add("SetSteps", smproperty.intvector(name="Steps", default_values=300)(
        smdomain.intrange(min=1, max=100000)(_doc(
            "Time steps advertised to the animation: time T shows the state after T steps.")(
            _setter(_ParticleFilter.SetSteps)))))
    groups = ['<PropertyGroup label="Simulation"><Property name="Particles"/><Property name="Seed"/>'
              '<Property name="Speed"/><Property name="Steps"/></PropertyGroup>']
    for rule, about in kinvis.rule_parameters().items():
        names = []
        switch = f"Rule_{rule}"

        set_rule = smproperty.intvector(name=switch, label=f"{rule.capitalize()} On",
                                        default_values=int(about["enabled"]))(
            smdomain.xml('<BooleanDomain name="bool"/>')(_bound(_ParticleFilter._set_rule, rule, f"Set{switch}")))
        add(f"Set{switch}", set_rule)
        names.append(switch)
        for parameter, spec in about["parameters"].items():
            key = f"{rule}.{parameter}"
            prop = f"{rule}_{parameter}"

            set_parameter = smproperty.doublevector(name=prop, label=f"{rule.capitalize()} {parameter.capitalize()}",
                                                    default_values=float(spec["value"]))(
                smdomain.doublerange(min=float(spec["min"]), max=float(spec["max"]))(
                    _doc(spec["doc"])(_bound(_ParticleFilter._set_parameter, key, f"Set{prop}"))))
            add(f"Set{prop}", set_parameter)
            names.append(prop)
        groups.append(f'<PropertyGroup label="Rule: {rule}">' +
                      "".join(f'<Property name="{n}"/>' for n in names) + "</PropertyGroup>")
    # Time steps as an information property, so the animation scene sees them.
    def timesteps(self):
        return None
    add("GetTimestepValues", smproperty.doublevector(
        name="TimestepValues", information_only="1", si_class="vtkSITimeStepsProperty")(
            _named(timesteps, "GetTimestepValues")))

    # The panel groups, after every property (properties are emitted sorted by method name).
    def groups_holder(self):
        return None
    add("zz_PropertyGroups", smproperty.xml("".join(groups))(_named(groups_holder, "zz_PropertyGroups")))
    return cls


def _simulation_properties(particles):
    return lambda cls: _with_simulation_properties(cls, particles)


@smproxy.filter(name="KinvisParticlesSurface", label="Kinetic Particles (Surface)")
@smproperty.input(name="Input", port_index=0)
@smdomain.datatype(dataTypes=["vtkPolyData"], composite_data_supported=False)
@_simulation_properties(particles=20000)
class KineticParticlesSurface(_ParticleFilter):
    """Particles flowing over a triangle surface under the paper's rules."""

    def __init__(self):
        super().__init__("vtkPolyData")

    def _input(self, input_info):
        return vtkPolyData.GetData(input_info, 0)

    def _source(self, data):
        return _mesh_of(data)


@smproxy.filter(name="KinvisParticlesVolume", label="Kinetic Particles (Volume)")
@smproperty.input(name="Input", port_index=0)
@smdomain.datatype(dataTypes=["vtkImageData"], composite_data_supported=False)
@_simulation_properties(particles=1500)
class KineticParticlesVolume(_ParticleFilter):
    """Particles on level sets of a volume's point scalars (Sec. IV-A: the gradient is the normal)."""

    def __init__(self):
        super().__init__("vtkImageData")
        self._isovalues = []
        self._ptf = ""
        self._array = ""  # the point array; "" = the active scalars
        self._scale = 1.0

    def _input(self, input_info):
        return vtkImageData.GetData(input_info, 0)

    def _source(self, data):
        # (vtkAlgorithm::GetInputArrayToProcess is not reachable from Python: the name is kept.)
        return interop.volume_from_vtk(data, self._array or None)

    def _extra(self, data, input_info, ranks):
        keywords = {"scale": self._scale}
        if self._isovalues:
            keywords["iso"] = list(self._isovalues)
        elif self._ptf:
            keywords["ptf"] = self._ptf
        if ranks is not None:
            # A piece: particles live in the cells it owns; its ghost layers only shape the fields.
            owned = _owned_box(data)
            if owned is not None:
                keywords["owned_box"] = owned
            if self._speed <= 0:  # the whole image's default speed, not the piece's
                keywords["speed"] = kinvis.DEFAULT_SPEED_PER_DIAGONAL * _whole_diagonal(data, input_info)
        return keywords

    def RequestUpdateExtent(self, request, in_info, out_info):
        # Ghost layers, so that the fields (gradient, Hessian) are two-sided at the piece's
        # boundary: the derivative kernels' reach at this scale (kinvis.field_margin).
        ghosts = vtkStreamingDemandDrivenPipeline.UPDATE_NUMBER_OF_GHOST_LEVELS()
        out = out_info.GetInformationObject(0)
        asked = out.Get(ghosts) if out.Has(ghosts) else 0
        in_info[0].GetInformationObject(0).Set(ghosts, asked + kinvis.field_margin(self._scale))
        return 1

    @smproperty.doublevector(name="Scale", default_values=1.0)
    @smdomain.doublerange(min=0.25, max=16.0)
    @smhint.xml("<Documentation>Derivative kernel sigma, in voxels: larger smooths the normals and"
                " curvature of noisy data.</Documentation>")
    def SetScale(self, value):
        self._set("_scale", float(value))

    @smproperty.xml("""
        <StringVectorProperty name="Scalars" command="SetInputArrayToProcess"
                              number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
          <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="inputs_array">
            <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
          </ArrayListDomain>
          <Documentation>The point scalar whose level sets the particles live on.</Documentation>
        </StringVectorProperty>""")
    def SetInputArrayToProcess(self, idx, port, connection, field, name):
        if name != self._array:
            self._array = name
            self._changed()
        return super().SetInputArrayToProcess(idx, port, connection, field, name)

    @smproperty.doublevector(name="Isovalues", number_of_elements=0, repeat_command=1,
                             number_of_elements_per_command=1, use_index=0,
                             clean_command="ClearIsovalues")
    @smhint.xml("<Documentation>Level sets the particles live on (a narrow particle transfer function);"
                " none: chosen from the data, as the command line does.</Documentation>")
    def SetIsovalues(self, value):
        self._isovalues.append(float(value))
        self._changed()

    def ClearIsovalues(self):
        self._isovalues = []
        self._changed()

    @smproperty.stringvector(name="ParticleTF", default_values="")
    @smdomain.filelist()
    @smhint.filechooser(extensions="txt", file_description="kinvis particle transfer function")
    def SetParticleTF(self, path):
        self._set("_ptf", path)


@smproxy.filter(name="KinvisPrincipalCurvature", label="Principal Curvature")
@smproperty.input(name="Input", port_index=0)
@smdomain.datatype(dataTypes=["vtkPolyData"], composite_data_supported=False)
class PrincipalCurvature(VTKPythonAlgorithmBase):
    """k1, k2 (|k1| >= |k2|, 1/world units) and the first principal direction d1 as point arrays
    of a triangle surface, by the library's estimator (docs/curvature.md)."""

    def __init__(self):
        super().__init__(nInputPorts=1, nOutputPorts=1, inputType="vtkPolyData", outputType="vtkPolyData")
        self._method = "height"
        self._rings = 2

    @smproperty.stringvector(name="Method", default_values="height")
    @smdomain.xml('<StringListDomain name="list"><String value="height"/><String value="face"/></StringListDomain>')
    def SetMethod(self, method):
        if method != self._method:
            self._method = method
            self.Modified()

    @smproperty.intvector(name="Rings", default_values=2)
    @smdomain.intrange(min=1, max=4)
    def SetRings(self, rings):
        if rings != self._rings:
            self._rings = int(rings)
            self.Modified()

    def RequestData(self, request, in_info, out_info):
        surface = vtkPolyData.GetData(in_info[0], 0)
        k1, k2, d1 = kinvis.curvature(_mesh_of(surface), method=self._method, rings=self._rings)
        output = vtkPolyData.GetData(out_info, 0)
        output.ShallowCopy(surface)
        for name, values in (("k1", k1), ("k2", k2), ("d1", d1)):
            array = numpy_support.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
            array.SetName(name)
            output.GetPointData().AddArray(array)
        return 1


def _mesh_of(surface):
    """A kinvis.Mesh of a vtkPolyData, its polygons triangulated first when they need it."""
    polys = numpy_support.vtk_to_numpy(surface.GetPolys().GetData()) if surface.GetPolys() else None
    if polys is None or polys.size == 0:
        raise ValueError("Kinetic Particles: the input has no polygons (a triangle surface is needed)")
    if polys.size % 4 or np.any(polys[::4] != 3):
        from vtkmodules.vtkFiltersCore import vtkTriangleFilter
        triangulate = vtkTriangleFilter()
        triangulate.SetInputData(surface)
        triangulate.Update()
        surface = triangulate.GetOutput()
    return interop.mesh_from_vtk(surface)
