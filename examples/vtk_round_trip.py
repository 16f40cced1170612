"""A VTK pipeline round trip: a vtkPolyData in, the particles out as a vtkPolyData (.vtp).

    python3 examples/vtk_round_trip.py [--out particles.vtp] [--quick]

The surface comes from a VTK source (any vtkPolyData of triangles works); the particles come
back as vertex cells with point arrays Direction, Age and Id, ready for a VTK or ParaView
pipeline (glyphs, colouring by Age).
"""

import argparse

import vtk

import kinvis


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="particles.vtp")
    parser.add_argument("--quick", action="store_true", help="small sizes (the test suite)")
    args = parser.parse_args()

    source = vtk.vtkParametricFunctionSource()
    source.SetParametricFunction(vtk.vtkParametricTorus())
    source.SetUResolution(60)
    source.SetVResolution(30)
    triangles = vtk.vtkTriangleFilter()
    triangles.SetInputConnection(source.GetOutputPort())
    clean = vtk.vtkCleanPolyData()  # one vertex per position, so the surface is connected
    clean.SetInputConnection(triangles.GetOutputPort())
    clean.Update()

    mesh = kinvis.interop.mesh_from_vtk(clean.GetOutput())
    sim = kinvis.Simulation(mesh, particles=1000 if args.quick else 20000, seed=1)
    sim.step(20 if args.quick else 300)
    particles = kinvis.interop.particles_to_vtk(sim)

    writer = vtk.vtkXMLPolyDataWriter()
    writer.SetFileName(args.out)
    writer.SetInputData(particles)
    writer.Write()
    print(f"wrote {particles.GetNumberOfPoints()} particles to {args.out}")


if __name__ == "__main__":
    main()
