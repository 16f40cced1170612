"""The paper's look for kinvis particles in ParaView (docs/paraview.md): particles as point
gaussians over the shaded surface or the volume rendering, coloured by direction temperature
(Sec. IV-E: moving toward the viewer warm, receding cool) for the view's camera.

    from kinvis_look import show_particles
    show_particles(particles, view)            # after any camera change, call it again

Also usable as a ParaView macro (Macros > Add new macro): it styles the active source."""
from paraview import simple


def show_particles(particles, view=None, size_fraction=0.004):
    """Shows `particles` (a Kinetic Particles filter) in `view` the paper's way and returns the
    display. Direction temperature depends on the eye: the colour is computed for the camera as
    it is now, by a Python Calculator on the filter's Direction array."""
    view = view or simple.GetActiveViewOrCreate("RenderView")
    eye = list(view.CameraPosition)
    temperature = simple.PythonCalculator(
        registrationName="DirectionTemperature", Input=particles, ArrayName="DirectionTemperature",
        Expression="dot(inputs[0].PointData['Direction'], norm([%r, %r, %r] - inputs[0].Points))" % tuple(eye))
    simple.Hide(particles, view)
    display = simple.Show(temperature, view)
    display.SetRepresentationType("Point Gaussian")
    bounds = particles.GetDataInformation().GetBounds()
    diagonal = ((bounds[1] - bounds[0]) ** 2 + (bounds[3] - bounds[2]) ** 2 + (bounds[5] - bounds[4]) ** 2) ** 0.5
    display.GaussianRadius = size_fraction * diagonal
    display.ShaderPreset = "Sphere"
    simple.ColorBy(display, ("POINTS", "DirectionTemperature"))
    lut = simple.GetColorTransferFunction("DirectionTemperature")
    lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(-1.0, 1.0)
    return display


if __name__ == "__main__":  # as a macro: the active source
    show_particles(simple.GetActiveSource())
    simple.Render()
