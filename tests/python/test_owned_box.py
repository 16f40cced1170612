"""owned_box=: a piece of a volume (one MPI rank's, docs/paraview.md) whose particles are born and
move inside the box it owns, while its ghost layers shape the fields there."""

import numpy as np
import pytest

import kinvis
from conftest import sphere_field

N, CUT, ISO = 40, 20, 12.0  # samples per axis; the piece owns z samples 0..CUT
OWNED = ((0.0, 0.0, 0.0), (N - 1.0, N - 1.0, float(CUT)))  # world box of z samples 0..CUT


def field():
    """A bumpy sphere (level sets with varying curvature), (Z, Y, X), spacing 1, origin 0."""
    f = sphere_field(N)
    z, y, x = np.meshgrid(*(np.arange(N, dtype=np.float32),) * 3, indexing="ij")
    return np.ascontiguousarray(f + 1.5 * np.sin(0.4 * x) * np.cos(0.3 * z), dtype=np.float32)


def state(source, steps=10, **keywords):
    sim = kinvis.Simulation(source, iso=ISO, particles=600, seed=3, **keywords)
    sim.step(steps)
    return sim, {name: np.array(getattr(sim, name)) for name in ("positions", "normals", "curvatures")}


@pytest.mark.parametrize("scale", [1.0, 2.0])
def test_a_piece_with_field_margin_ghost_layers_gives_the_whole_volumes_particles(scale):
    whole = field()
    _, reference = state(kinvis.Volume(whole), owned_box=OWNED, scale=scale)
    margin = kinvis.field_margin(scale)
    piece = kinvis.Volume(np.ascontiguousarray(whole[:CUT + 1 + margin]))
    _, ghosted = state(piece, owned_box=OWNED, scale=scale)
    for name, values in reference.items():
        np.testing.assert_allclose(ghosted[name], values, rtol=0, atol=1e-5, err_msg=name)
    # Fewer ghost layers than the kernels reach: the fields at the cut differ, and so do the particles.
    short = kinvis.Volume(np.ascontiguousarray(whole[:CUT + margin - 2]))
    _, shortened = state(short, owned_box=OWNED, scale=scale)
    assert np.abs(shortened["curvatures"] - reference["curvatures"]).max() > 1e-3


def test_particles_are_born_and_stay_in_the_owned_box_and_the_halves_share_the_area():
    volume = kinvis.Volume(field())
    whole, _ = state(volume, steps=0)
    halves = [((0.0, 0.0, 0.0), (N - 1.0, N - 1.0, float(CUT))),
              ((0.0, 0.0, float(CUT)), (N - 1.0, N - 1.0, N - 1.0))]
    areas = []
    for lo, hi in halves:
        sim, _ = state(volume, steps=0, owned_box=(lo, hi))
        for steps in (0, 60):  # at birth, and after the rules and density control moved them
            sim.step(steps)
            p = np.array(sim.positions)
            assert len(p) == 600
            assert np.all(p >= np.array(lo) - 1e-4) and np.all(p <= np.array(hi) + 1e-4), steps
        # Near the owned box's cut face as often as elsewhere: the particles reach it.
        assert np.mean(np.abs(p[:, 2] - CUT) < 1.0) > 0.01
        areas.append(sim.spacing ** 2 * 600)  # spacing = sqrt(area / particles)
    whole_area = whole.spacing ** 2 * 600
    assert sum(areas) == pytest.approx(whole_area, rel=1e-4)
    assert areas[0] == pytest.approx(areas[1], rel=0.15)


def test_bad_owned_boxes_are_refused_with_the_keyword_named(torus):
    volume = kinvis.Volume(field())
    for bad in [((0, 0, 0),), ((0, 0, 0), (1, 1)), ((5, 0, 0), (1, 1, 1)), ((0, 0, np.nan), (1, 1, 1)), "box"]:
        with pytest.raises(kinvis.InputError, match="owned_box"):
            kinvis.Simulation(volume, iso=ISO, owned_box=bad)
    with pytest.raises(kinvis.InputError, match="overlap"):
        kinvis.Simulation(volume, iso=ISO, owned_box=((100, 100, 100), (200, 200, 200)))
    with pytest.raises(kinvis.InputError, match="owned_box"):
        kinvis.Simulation(torus, owned_box=OWNED)


def test_field_margin_is_the_kernel_reach_plus_one():
    assert kinvis.field_margin() == 4  # sigma 1 voxel: 3 taps each side, +1 for a differenced Hessian
    assert kinvis.field_margin(2.0) == 7
    assert kinvis.field_margin(0.25) == kinvis.field_margin(1.0)  # label maps are smoothed by 1 voxel
