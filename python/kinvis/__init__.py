"""kinvis: kinetic visualization of static 3-D shape.

Particles flow over a triangle mesh or the level sets of a scalar volume under the rules of
Lum, Stompel and Ma (IEEE TVCG 2003), so that their motion shows the shape. This package is a
front end over the same C++ library as the `kinvis` command line (docs/python.md):

    import kinvis
    torus = kinvis.builtin("torus?R=1&r=0.4")
    sim = kinvis.Simulation(torus, particles=5000, seed=1)
    sim.rules["pcd"].k = 0.2
    sim.step(100)
    sim.positions            # (N, 3) read-only view
    image = kinvis.render(torus, width=640, height=480)   # (480, 640, 4) uint8

Bad input raises kinvis.InputError (a ValueError) with the command line's one-line message.
"""

from ._kinvis import (  # noqa: F401
    DEFAULT_SPEED_PER_DIAGONAL,
    InputError,
    Mesh,
    Rule,
    Rules,
    Simulation,
    Volume,
    bake,
    bake_keywords,
    builtin,
    curvature,
    field_margin,
    option_schema,
    play,
    play_keywords,
    render,
    render_keywords,
    render_video,
    set_threads,
    set_verbosity,
    rule_parameters,
    simulation_keywords,
)
from . import interop  # noqa: F401

__all__ = [
    "DEFAULT_SPEED_PER_DIAGONAL",
    "InputError",
    "Mesh",
    "Rule",
    "Rules",
    "Simulation",
    "Volume",
    "bake",
    "builtin",
    "curvature",
    "field_margin",
    "interop",
    "option_schema",
    "play",
    "render",
    "render_keywords",
    "render_video",
    "set_threads",
    "set_verbosity",
    "rule_parameters",
    "simulation_keywords",
]
