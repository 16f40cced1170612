#!/usr/bin/python3
"""VTK's CPU ray caster on a scan, for the side-by-side run in docs/PERFORMANCE.md.

Renders SCAN (a MetaImage file, e.g. from `write_scan 512 s512.mhd`) with
vtkFixedPointVolumeRayCastMapper at 1024 x 768, shaded, with linear interpolation, a sampling step
of half the smallest spacing and the TF points of the volume benchmark's BM_ScanFrame
(transparent below 1400, bone from 1800), the whole scan in view. Prints the median time of
FRAMES frames after a first one, in milliseconds, as one JSON line; with a third argument, writes
the last frame there as PNG. Needs a display (run under xvfb-run).

    xvfb-run -a bench/vtk_raycast.py s512.mhd 5 vtk.png
"""
import json
import statistics
import sys
import time

import vtk

TF_POINTS = [(0, 0, 0, 0, 0), (1400, 0.9, 0.85, 0.75, 0), (1800, 0.95, 0.9, 0.8, 0.6), (4095, 1, 1, 1, 0.8)]


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    frames = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    reader = vtk.vtkMetaImageReader()
    reader.SetFileName(path)
    reader.Update()
    spacing = min(reader.GetOutput().GetSpacing())

    mapper = vtk.vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(0.5 * spacing)
    color = vtk.vtkColorTransferFunction()
    opacity = vtk.vtkPiecewiseFunction()
    for value, r, g, b, a in TF_POINTS:
        color.AddRGBPoint(value, r, g, b)
        opacity.AddPoint(value, a)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(spacing)  # opacities per voxel, as kinvis's TF
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    renderer.SetBackground(0.10, 0.11, 0.13)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(1024, 768)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    window.Render()  # the first frame builds the mapper's gradient tables

    times = []
    for _ in range(frames):
        renderer.GetActiveCamera().Azimuth(0.25)  # a new view, so every frame is cast again
        start = time.perf_counter()
        window.Render()
        times.append(time.perf_counter() - start)
    print(json.dumps({"renderer": "vtkFixedPointVolumeRayCastMapper", "scan": path, "frames": frames,
                      "median_ms": round(1000 * statistics.median(times), 1),
                      "times_ms": [round(1000 * t, 1) for t in times]}))
    if len(sys.argv) > 3:
        grab = vtk.vtkWindowToImageFilter()
        grab.SetInput(window)
        writer = vtk.vtkPNGWriter()
        writer.SetFileName(sys.argv[3])
        writer.SetInputConnection(grab.GetOutputPort())
        writer.Write()


if __name__ == "__main__":
    main()
