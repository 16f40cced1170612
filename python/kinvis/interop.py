"""Conversions between kinvis objects and other Python libraries' (docs/python.md "Interop").

Every function imports its library only when called, so kinvis needs none of them:
meshio (python3-meshio), nibabel (python3-nibabel) and VTK (python3-vtk9, or ParaView's own from
python3-paraview: only the vtkmodules package is used).
"""

import numpy as np

from ._kinvis import Mesh, Simulation, Volume


def mesh_from_meshio(mesh):
    """A kinvis.Mesh from a meshio.Mesh's points and triangle cells (other cells are ignored)."""
    triangles = [block.data for block in mesh.cells if block.type == "triangle"]
    if not triangles:
        raise ValueError("meshio mesh: expected triangle cells, found " +
                         ", ".join(block.type for block in mesh.cells))
    return Mesh(np.ascontiguousarray(mesh.points[:, :3], dtype=np.float64),
                np.ascontiguousarray(np.concatenate(triangles), dtype=np.int64))


def volume_from_nibabel(image):
    """A kinvis.Volume from a nibabel image (NIfTI, ...): its data, and its affine as the world
    placement (spacing, origin and direction cosines, in the image's RAS world frame)."""
    data = np.asanyarray(image.dataobj)
    if data.ndim == 4 and data.shape[3] == 1:
        data = data[..., 0]
    if data.ndim != 3:
        raise ValueError(f"nibabel image: expected 3-D data, got shape {data.shape}")
    affine = np.asarray(image.affine, dtype=np.float64)
    linear = affine[:3, :3]
    spacing = np.linalg.norm(linear, axis=0)
    if np.any(spacing <= 0):
        raise ValueError("nibabel image: the affine has a zero-length axis")
    direction = linear / spacing
    # nibabel indexes data[i, j, k] with i the fastest axis in the file; kinvis wants [k, j, i].
    values = np.ascontiguousarray(np.transpose(data, (2, 1, 0)))
    return Volume(values, spacing=tuple(spacing), origin=tuple(affine[:3, 3]), direction=direction)


def mesh_from_vtk(polydata):
    """A kinvis.Mesh from a vtkPolyData of triangles (run vtkTriangleFilter first for others)."""
    from vtkmodules.util import numpy_support
    points = numpy_support.vtk_to_numpy(polydata.GetPoints().GetData())
    polys = numpy_support.vtk_to_numpy(polydata.GetPolys().GetData())
    if polys.size % 4 or np.any(polys[::4] != 3):
        raise ValueError("vtkPolyData: expected triangles only; apply vtkTriangleFilter first")
    faces = polys.reshape(-1, 4)[:, 1:]
    return Mesh(np.ascontiguousarray(points, dtype=np.float64), np.ascontiguousarray(faces, dtype=np.int64))


def volume_from_vtk(image, array=None):
    """A kinvis.Volume from a vtkImageData's point scalars (or the point array named `array`, or
    a vtkDataArray given itself). The world placement is the image's: origin, spacing and, for a
    piece of a larger image (its extent starting past 0, as ParaView hands each MPI rank), where
    the piece lies."""
    from vtkmodules.util import numpy_support
    if array is None:
        data = image.GetPointData().GetScalars()
    elif isinstance(array, str):
        data = image.GetPointData().GetArray(array)
    else:
        data = array
    if data is None:
        raise ValueError("vtkImageData: no point scalars" + (f" named {array!r}" if isinstance(array, str) else ""))
    if data.GetNumberOfComponents() != 1:
        raise ValueError("vtkImageData: expected one component per point")
    nx, ny, nz = image.GetDimensions()
    values = numpy_support.vtk_to_numpy(data).reshape(nz, ny, nx)
    spacing = image.GetSpacing()
    extent = image.GetExtent()
    origin = [image.GetOrigin()[a] + extent[2 * a] * spacing[a] for a in range(3)]
    return Volume(np.ascontiguousarray(values), spacing=spacing, origin=tuple(origin))


def particles_to_vtk(simulation: Simulation):
    """The particles as a vtkPolyData of vertex cells with point arrays Direction, Normal, Age,
    Id, k1, k2, Curvature (sqrt(k1^2 + k2^2), what curvature colouring maps), GradientMagnitude
    (|grad f|, what gradient colouring maps; 1 on a mesh), PrincipalDirection and Anisotropy."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    positions = np.array(simulation.positions, dtype=np.float32)
    n = len(positions)
    points = vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(positions, deep=True))
    cells = vtkCellArray()
    connectivity = np.empty(2 * n, dtype=np.int64)
    connectivity[0::2] = 1
    connectivity[1::2] = np.arange(n)
    cells.SetCells(n, numpy_support.numpy_to_vtkIdTypeArray(connectivity, deep=True))
    out = vtkPolyData()
    out.SetPoints(points)
    out.SetVerts(cells)
    k = np.array(simulation.curvatures)
    for name, values in (("Direction", simulation.directions), ("Normal", simulation.normals),
                         ("Age", simulation.ages), ("Id", simulation.ids.astype(np.int64)),
                         ("k1", k[:, 0]), ("k2", k[:, 1]), ("Curvature", np.hypot(k[:, 0], k[:, 1])),
                         ("GradientMagnitude", simulation.gradient_magnitudes),
                         ("PrincipalDirection", simulation.principal_directions),
                         ("Anisotropy", simulation.anisotropies)):
        array = numpy_support.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
        array.SetName(name)
        out.GetPointData().AddArray(array)
    return out
