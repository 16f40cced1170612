"""Meshes and volumes from NumPy arrays, files and other libraries."""

import logging

import numpy as np
import pytest

import kinvis
from conftest import icosphere, sphere_field


def test_curvature_of_a_meshio_mesh_equals_the_command_line_line_for_line(cli, tmp_path):
    meshio = pytest.importorskip("meshio")
    vertices, faces = icosphere(3)
    # Shuffle the vertex order, as exported meshes often are: both must follow the file's order.
    rng = np.random.default_rng(4)
    perm = rng.permutation(len(vertices))
    inverse = np.argsort(perm)
    vertices, faces = vertices[perm] * np.float32(2.5), inverse[faces]
    path = tmp_path / "sphere.ply"
    meshio.write(str(path), meshio.Mesh(vertices, [("triangle", faces)]), binary=True)
    mesh = kinvis.interop.mesh_from_meshio(meshio.read(str(path)))
    k1, k2, d1 = kinvis.curvature(mesh)
    out = tmp_path / "k.txt"
    cli("curvature", path, "-o", out)
    lines = out.read_text().splitlines()
    assert len(lines) == len(vertices) == len(k1)
    expected = np.array([[float(x) for x in line.split()] for line in lines])
    np.testing.assert_allclose(k1, expected[:, 0], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(k2, expected[:, 1], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(d1, expected[:, 2:], rtol=1e-7, atol=1e-9)
    # A sphere of radius 2.5: both curvatures 1/2.5 (the comparison above is not of constants).
    assert np.allclose(k1, 0.4, rtol=0.02) and np.allclose(k2, 0.4, rtol=0.02)


def test_a_volume_from_an_array_and_from_its_nifti_file_give_the_same_particles(tmp_path):
    nib = pytest.importorskip("nibabel")
    spacing = (0.75, 1.0, 1.5)  # exact in binary, so the affine gives them back exactly
    values = sphere_field(28, spacing)
    affine = np.diag([*spacing, 1.0])
    path = tmp_path / "ball.nii.gz"
    nib.save(nib.Nifti1Image(np.transpose(values, (2, 1, 0)), affine), str(path))

    from_array = kinvis.Volume(values, spacing=spacing)
    from_file = kinvis.interop.volume_from_nibabel(nib.load(str(path)))
    np.testing.assert_array_equal(from_file.values, from_array.values)
    assert from_file.spacing == pytest.approx(list(spacing))
    a = kinvis.Simulation(from_array, iso=8.0, particles=1500, seed=2)
    b = kinvis.Simulation(from_file, iso=8.0, particles=1500, seed=2)
    a.step(10), b.step(10)
    np.testing.assert_array_equal(a.positions, b.positions)
    # On the level set |p - c| = 8 in world units, which the anisotropic spacing would break.
    centre = (np.array(values.shape[::-1]) - 1) / 2 * np.array(spacing)
    radii = np.linalg.norm(a.positions - centre, axis=1)
    assert np.abs(radii - 8.0).max() < 0.25  # a fifth of a voxel; ignoring the spacing would be off by units
    # kinvis's own reader agrees on the samples and the voxel size.
    loaded = kinvis.Volume.load(str(path))
    np.testing.assert_array_equal(loaded.values, values)
    assert loaded.spacing == pytest.approx(list(spacing))


def test_bad_arrays_raise_a_clear_value_error():
    vertices, faces = icosphere(1)
    with pytest.raises(ValueError, match=r"vertices: expected an \(N, 3\) array, got shape \(42, 2\)"):
        kinvis.Mesh(vertices[:, :2].copy(), faces)
    with pytest.raises(ValueError, match="C-contiguous"):
        kinvis.Mesh(np.asfortranarray(vertices), faces)
    bad = vertices.copy()
    bad[5, 1] = np.nan
    with pytest.raises(ValueError, match="vertices: row 5 is not finite"):
        kinvis.Mesh(bad, faces)
    wrong = faces.copy()
    wrong[3, 2] = 99
    with pytest.raises(ValueError, match=r"faces: row 3 has vertex index 99, expected 0\.\.41"):
        kinvis.Mesh(vertices, wrong)
    with pytest.raises(ValueError, match="vertices: expected at least 3 rows, got 0"):
        kinvis.Mesh(np.zeros((0, 3), dtype=np.float32), faces)
    with pytest.raises(ValueError, match="faces: expected a numeric array of kind"):
        kinvis.Mesh(vertices, faces.astype(np.float32))
    with pytest.raises(ValueError, match=r"array: expected a 3-D \(Z, Y, X\) array"):
        kinvis.Volume(np.zeros((4, 4), dtype=np.float32))
    field = sphere_field(8)
    field[1, 2, 3] = np.inf
    with pytest.raises(ValueError, match="not finite"):
        kinvis.Volume(field)
    with pytest.raises(ValueError, match="spacing"):
        kinvis.Volume(sphere_field(8), spacing=(1, 0, 1))
    with pytest.raises(kinvis.InputError, match="file not found"):
        kinvis.Volume.load("/nonexistent/v.nrrd")
    # A volume of one value has no level set: said so, not that a transfer function is empty.
    with pytest.raises(kinvis.InputError, match="every sample is 3: the volume has no level set to show"):
        kinvis.Simulation(kinvis.Volume(np.full((8, 8, 8), 3, dtype=np.uint8)), particles=10)
    # A mesh 1e25 across cannot be simulated in single precision (its positions became NaN).
    with pytest.raises(kinvis.InputError, match="world units across; expected between 1e-18 and 1e\\+18"):
        kinvis.Simulation(kinvis.Mesh(vertices * 1e25, faces), particles=10)


def test_mesh_arrays_keep_their_rows_and_any_dtype():
    vertices, faces = icosphere(3)
    mesh = kinvis.Mesh(vertices.astype(np.float64), faces.astype(np.uint32))
    np.testing.assert_array_equal(mesh.vertices, vertices)
    np.testing.assert_array_equal(mesh.faces, faces)
    k1, k2, _ = kinvis.curvature(mesh)
    assert len(k1) == len(vertices) and np.allclose(k2, 1.0, rtol=0.05)
    # Nested lists and tuples are arrays too, as numpy.asarray takes them (they were a TypeError).
    from_lists = kinvis.Mesh(vertices.tolist(), tuple(map(tuple, faces.tolist())))
    np.testing.assert_array_equal(from_lists.vertices, vertices)
    np.testing.assert_array_equal(from_lists.faces, faces)
    volume = kinvis.Volume(sphere_field(8).tolist())
    np.testing.assert_array_equal(volume.values, sphere_field(8))
    with pytest.raises(ValueError, match="faces: expected a numeric array of kind 'iu', got dtype float64"):
        kinvis.Mesh(vertices.tolist(), [[0, 1, 2.5]])
    with pytest.raises(ValueError, match="vertices: expected a numeric array of kind 'fiu', got dtype <U3"):
        kinvis.Mesh([["abc"] * 3] * 3, [[0, 1, 2]])


def test_vtk_round_trip():
    vtk = pytest.importorskip("vtk")
    source = vtk.vtkSphereSource()
    source.SetThetaResolution(40)
    source.SetPhiResolution(20)
    source.SetRadius(2.0)
    source.Update()
    mesh = kinvis.interop.mesh_from_vtk(source.GetOutput())
    sim = kinvis.Simulation(mesh, particles=800, seed=1)
    sim.step(5)
    particles = kinvis.interop.particles_to_vtk(sim)
    assert particles.GetNumberOfPoints() == 800 and particles.GetNumberOfVerts() == 800
    ids = particles.GetPointData().GetArray("Id")
    assert ids.GetValue(0) == sim.ids[0]
    radii = np.linalg.norm(sim.positions, axis=1)
    assert np.abs(radii - 2.0).max() < 0.02  # on the (faceted) sphere

    image = vtk.vtkImageData()
    values = sphere_field(16)
    image.SetDimensions(16, 16, 16)
    image.SetSpacing(1.0, 1.0, 1.0)
    from vtk.util import numpy_support
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(values.ravel(), deep=True))
    volume = kinvis.interop.volume_from_vtk(image)
    np.testing.assert_array_equal(volume.values, values)


def test_messages_go_to_the_kinvis_logger_with_keyword_spelling(caplog):
    caplog.set_level(logging.INFO, logger="kinvis")
    # No iso given: the library picks one from the data and says how to change it, as a keyword.
    kinvis.Simulation(kinvis.Volume(sphere_field(16)), particles=200, seed=1)
    chosen = [r for r in caplog.records if r.name == "kinvis" and r.getMessage().startswith("iso ")]
    assert len(chosen) == 1, [r.getMessage() for r in caplog.records]
    assert chosen[0].levelno == logging.INFO
    assert "iso= to change" in chosen[0].getMessage()
    assert "--" not in chosen[0].getMessage()


def test_a_mesh_far_from_the_origin_for_its_size_is_named(caplog):
    # float64 vertices of a georeferenced scan: kinvis holds float32, whose steps at 4.2e6 are 0.5,
    # far more than the unit icosphere's edges. One warning says so; near the origin none.
    caplog.set_level(logging.WARNING, logger="kinvis")
    vertices, faces = icosphere(3)
    kinvis.Mesh(vertices.astype(np.float64) + (4.2e6, 5.1e5, 300.0), faces)
    far = [r.getMessage() for r in caplog.records if r.name == "kinvis"]
    assert len(far) == 1, far
    assert far[0].startswith("vertices: coordinates reach 4.2e+06"), far[0]
    assert "move the mesh near the origin" in far[0]
    caplog.clear()
    kinvis.Mesh(vertices, faces)
    assert [r.getMessage() for r in caplog.records if r.name == "kinvis"] == []
