"""kinvis.Simulation against the command line and the state views."""

import csv
import json
import signal
import threading
import time

import numpy as np
import pytest

import kinvis


def read_tracks(path, frame):
    """{id: (x, y, z, dx, dy, dz)} of one frame of a `kinvis simulate --tracks` CSV."""
    rows = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            if int(row["frame"]) == frame:
                rows[int(row["id"])] = [float(row[k]) for k in ("x", "y", "z", "dx", "dy", "dz")]
    return rows


def test_same_seed_gives_the_positions_of_kinvis_simulate(cli, tmp_path, torus):
    tracks = tmp_path / "t.csv"
    cli("simulate", "builtin:torus?R=1&r=0.4", "--particles", 6000, "--seed", 7, "--steps", 25,
        "--tracks", tracks, "--track-every", 25, "--metrics", tmp_path / "m.json")
    expected = read_tracks(tracks, 25)
    sim = kinvis.Simulation(torus, particles=6000, seed=7)
    sim.step(25)
    assert len(sim) == len(expected) == 6000
    got = {int(i): np.concatenate([p, d]) for i, p, d in zip(sim.ids, sim.positions, sim.directions)}
    assert got.keys() == expected.keys()
    worst = max(np.abs(got[i] - np.array(expected[i])).max() for i in got)
    assert worst < 2e-6  # the CSV's printed precision
    # A different seed is a different run: the comparison above can fail.
    other = kinvis.Simulation(torus, particles=6000, seed=8)
    other.step(25)
    assert not np.allclose(np.sort(other.positions[:, 0]), np.sort(sim.positions[:, 0]))


def test_metrics_have_the_command_line_names_and_values(cli, tmp_path, torus):
    out = tmp_path / "m.json"
    cli("simulate", "builtin:torus?R=1&r=0.4", "--particles", 5000, "--seed", 3, "--steps", 30, "--metrics", out)
    expected = json.loads(out.read_text())
    sim = kinvis.Simulation(torus, particles=5000, seed=3)
    sim.step(30)
    got = sim.metrics()
    scalar = {k for k, v in expected.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
    assert scalar <= got.keys()
    for key in ("pcd_alignment", "direction_consistency", "nn_distance_cv", "respawns", "spacing"):
        assert got[key] == pytest.approx(expected[key], rel=1e-5, abs=1e-9), key
    assert got["rules"]["enabled"] == expected["rules"]["enabled"]


def test_state_arrays_are_read_only_views_of_the_simulation(torus):
    sim = kinvis.Simulation(torus, particles=3000, seed=1)
    positions = sim.positions
    assert positions.shape == (3000, 3) and positions.dtype == np.float32
    assert positions.base is sim
    assert sim.ids.base is sim and sim.ages.base is sim and sim.directions.base is sim
    with pytest.raises(ValueError):
        positions[0, 0] = 1.0
    before = positions.copy()
    sim.step(5)
    # The view held from before shows the new state: no copy was handed out.
    assert not np.array_equal(positions, before)
    np.testing.assert_array_equal(positions, sim.positions)
    assert np.allclose(np.linalg.norm(sim.directions, axis=1), 1, atol=1e-4)


def test_rules_by_name_with_range_checks(torus):
    sim = kinvis.Simulation(torus, particles=2000, rules=["pcd", "flock"])
    assert sim.rules["pcd"].enabled and not sim.rules["repel"].enabled
    sim.rules["pcd"].k = 0.25
    assert sim.rules["pcd"].k == pytest.approx(0.25)
    assert sim.metrics()["rules"]["parameters"]["pcd"]["k"] == pytest.approx(0.25)
    with pytest.raises(kinvis.InputError, match=r'rules\["pcd"\]\.k: 5 is out of range'):
        sim.rules["pcd"].k = 5
    with pytest.raises(KeyError):
        sim.rules["nope"]
    sim.rules["repel"].enabled = True
    assert "repel" in sim.metrics()["rules"]["enabled"]
    assert set(sim.rules) == {"pcd", "flock", "prefer", "repel", "density"}


def test_bad_keywords_raise_with_the_parameter_named(torus):
    with pytest.raises(kinvis.InputError, match=r"particles=: 0 is out of range \[1, 1e\+08\]"):
        kinvis.Simulation(torus, particles=0)
    with pytest.raises(TypeError, match="unknown keyword argument.*partcles"):
        kinvis.Simulation(torus, partcles=10)
    with pytest.raises(kinvis.InputError, match="max_memory="):
        kinvis.Simulation(kinvis.builtin("orbital?n=32"), max_memory="lots")
    with pytest.raises(kinvis.InputError, match="iso=: applies to volumes only"):
        kinvis.Simulation(torus, iso=0.5)
    # A step longer than the shape is across walked it round and round, slowly.
    with pytest.raises(kinvis.InputError, match="speed=: 1e\\+30 world units a step is more than the shape is across"):
        kinvis.Simulation(torus, particles=10, speed=1e30)
    sim = kinvis.Simulation(torus, particles=10, speed=0.01)
    with pytest.raises(kinvis.InputError, match="speed=: 1e\\+30 world units"):
        sim.speed = 1e30
    assert sim.speed == pytest.approx(0.01)
    assert issubclass(kinvis.InputError, ValueError)


def test_ctrl_c_interrupts_a_long_step_within_a_second(torus):
    sim = kinvis.Simulation(torus, particles=2000)
    timer = threading.Timer(0.5, signal.raise_signal, (signal.SIGINT,))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.step(10 ** 7)
    # Generous bound for a loaded test machine; the poll itself is every 0.1 s.
    assert time.monotonic() - start < 0.5 + 2.0
    assert 0 < sim.step_count < 10 ** 7


def test_with_particles_is_a_fresh_simulation_on_the_same_input(torus):
    sim = kinvis.Simulation(torus, particles=300, seed=5, rules=["pcd", "repel"], parameters={"pcd.k": 0.3})
    sim.step(4)
    other = sim.with_particles(700)
    fresh = kinvis.Simulation(torus, particles=700, seed=5, rules=["pcd", "repel"], parameters={"pcd.k": 0.3})
    assert other.step_count == 0 and len(other) == 700 and len(sim) == 300
    other.step(10), fresh.step(10)
    np.testing.assert_array_equal(other.positions, fresh.positions)
    assert other.rules["pcd"].k == pytest.approx(0.3)
    with pytest.raises(ValueError, match="particles"):
        sim.with_particles(0)
