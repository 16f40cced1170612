"""The kinvis filters in ParaView: the same particles as the kinvis package for the same seed and
step count, whatever order ParaView asks for times in; volume particles on their level set;
curvature of a sphere."""
import numpy as np

import kinvis
from conftest import arrays, fetch
from paraview import servermanager


def sphere_source(pv, radius):
    return pv.Sphere(ThetaResolution=48, PhiResolution=48, Radius=radius)


def test_surface_particles_match_the_kinvis_package_at_any_time_in_any_order(pv):
    sphere = sphere_source(pv, 1.5)
    particles = pv.KineticParticlesSurface(Input=sphere, Particles=1500, Seed=4)
    assert list(particles.TimestepValues)[:3] == [0.0, 1.0, 2.0]
    assert len(particles.TimestepValues) == particles.Steps + 1
    late = arrays(fetch(particles, 30.0))
    early = arrays(fetch(particles, 8.0))   # earlier: starts again
    again = arrays(fetch(particles, 30.0))  # later: steps on from 8
    assert len(late["Id"]) == 1500
    np.testing.assert_array_equal(late["points"], again["points"])
    np.testing.assert_array_equal(late["Direction"], again["Direction"])
    assert not np.array_equal(early["points"][: len(late["points"])], late["points"])

    # The same simulation run by the kinvis package on the same surface.
    surface = servermanager.Fetch(sphere)
    sim = kinvis.Simulation(kinvis.interop.mesh_from_vtk(surface), particles=1500, seed=4)
    sim.step(30)
    order = np.argsort(sim.ids)
    np.testing.assert_array_equal(late["points"], sim.positions[order])
    np.testing.assert_array_equal(late["Id"], sim.ids[order].astype(np.int64))

    # On the surface (the sphere is polygonal: within its chord sag), moving in its facets, which
    # tilt up to 3.75 degrees (sin = 0.065) from the sphere's tangent plane at 48 divisions.
    radii = np.linalg.norm(late["points"], axis=1)
    assert np.all(np.abs(radii - 1.5) < 0.01)
    assert np.abs(np.einsum("ij,ij->i", late["Direction"], late["points"] / radii[:, None])).max() < 0.07
    for name in ("Normal", "Age", "k1", "k2", "Curvature", "GradientMagnitude"):
        assert name in late
    assert np.median(late["Curvature"]) == np.float32(np.median(np.hypot(late["k1"], late["k2"])))
    assert abs(np.median(late["k1"]) - 1 / 1.5) < 0.05


def test_properties_change_the_simulation(pv):
    sphere = sphere_source(pv, 1.0)
    particles = pv.KineticParticlesSurface(Input=sphere, Particles=800, Seed=2)
    base = arrays(fetch(particles, 10.0))
    particles.Seed = 3
    other_seed = arrays(fetch(particles, 10.0))
    assert not np.array_equal(base["points"], other_seed["points"])
    particles.Seed = 2
    np.testing.assert_array_equal(arrays(fetch(particles, 10.0))["points"], base["points"])
    # Every rule parameter is a property with the library's range and default.
    for rule, about in kinvis.rule_parameters().items():
        for name, spec in about["parameters"].items():
            prop = particles.GetProperty(f"{rule}_{name}")
            assert prop is not None, f"{rule}.{name}"
            assert float(prop.GetData()) == np.float32(spec["value"])
    particles.PcdOn = 0
    particles.FlockOn = 0
    without = arrays(fetch(particles, 10.0))
    sim = kinvis.Simulation(kinvis.interop.mesh_from_vtk(servermanager.Fetch(sphere)), particles=800, seed=2,
                            rules=["repel", "density"])
    sim.step(10)
    np.testing.assert_array_equal(without["points"], sim.positions[np.argsort(sim.ids)])
    particles.PcdK = 0.4
    particles.PcdOn = 1
    with_pcd = arrays(fetch(particles, 10.0))
    sim = kinvis.Simulation(kinvis.interop.mesh_from_vtk(servermanager.Fetch(sphere)), particles=800, seed=2,
                            rules=["pcd", "repel", "density"], parameters={"pcd.k": 0.4})
    sim.step(10)
    np.testing.assert_array_equal(with_pcd["points"], sim.positions[np.argsort(sim.ids)])


def test_volume_particles_lie_on_the_chosen_level_set(pv):
    wavelet = pv.Wavelet(WholeExtent=[-16, 16, -16, 16, -16, 16])
    particles = pv.KineticParticlesVolume(Input=wavelet, Particles=1200, Seed=1, Isovalues=[160.0])
    particles.Scalars = ["POINTS", "RTData"]
    out = fetch(particles, 15.0)
    got = arrays(out)
    assert len(got["Id"]) == 1200
    # The kinvis package's particles on the same image, placed by its origin and extent.
    image = servermanager.Fetch(wavelet)
    sim = kinvis.Simulation(kinvis.interop.volume_from_vtk(image, "RTData"), iso=160.0, particles=1200, seed=1)
    sim.step(15)
    np.testing.assert_array_equal(got["points"], sim.positions[np.argsort(sim.ids)])
    assert sim.metrics()["surface_distance_max"] < 0.05  # voxels are 1 world unit
    # VTK's own probe of RTData where the particles are: near 160 (the library's field is smooth
    # between samples where VTK's is trilinear; RTData changes by about 10 per voxel here), and a
    # misplaced image would be off by tens.
    probe = pv.ResampleWithDataset(SourceDataArrays=wavelet, DestinationMesh=particles)
    probe.UpdatePipeline(15.0)
    from vtkmodules.util import numpy_support
    sampled = numpy_support.vtk_to_numpy(servermanager.Fetch(probe).GetPointData().GetArray("RTData"))
    assert np.median(np.abs(sampled - 160.0)) < 6.0 and abs(np.mean(sampled - 160.0)) < 2.0
    assert np.all(got["GradientMagnitude"] > 0)
    assert got["points"].min() >= -16.01 and got["points"].max() <= 16.01
    # Scale is the package's scale= (the derivative kernel's sigma).
    particles.Scale = 2.0
    smoother = arrays(fetch(particles, 15.0))
    sim = kinvis.Simulation(kinvis.interop.volume_from_vtk(image, "RTData"), iso=160.0, particles=1200, seed=1,
                            scale=2.0)
    sim.step(15)
    np.testing.assert_array_equal(smoother["points"], sim.positions[np.argsort(sim.ids)])
    assert not np.array_equal(smoother["points"], got["points"])


def test_principal_curvature_of_a_sphere(pv):
    sphere = sphere_source(pv, 2.0)
    curvature = pv.PrincipalCurvature(Input=sphere)
    data = fetch(curvature, 0.0)
    from vtkmodules.util import numpy_support
    k1 = numpy_support.vtk_to_numpy(data.GetPointData().GetArray("k1"))
    k2 = numpy_support.vtk_to_numpy(data.GetPointData().GetArray("k2"))
    d1 = numpy_support.vtk_to_numpy(data.GetPointData().GetArray("d1"))
    assert len(k1) == data.GetNumberOfPoints() and d1.shape == (len(k1), 3)
    # Away from the poles, where the UV sphere's triangles are slivers.
    z = numpy_support.vtk_to_numpy(data.GetPoints().GetData())[:, 2]
    body = np.abs(z) < 1.6
    assert np.allclose(k1[body], 0.5, rtol=0.05) and np.allclose(k2[body], 0.5, rtol=0.05)
    # Matches the package on the same surface, point for point.
    expected = kinvis.curvature(kinvis.interop.mesh_from_vtk(servermanager.Fetch(pv.Sphere(
        ThetaResolution=48, PhiResolution=48, Radius=2.0))))
    np.testing.assert_allclose(k1, expected[0])
