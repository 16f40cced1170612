"""kinvis.bake and kinvis.play: a loop baked once, played with no simulation."""

import json

import numpy as np
import pytest

import kinvis
from conftest import sphere_field


def test_bake_then_play_a_surface(tmp_path, cli, torus):
    bake = tmp_path / "torus.bake"
    summary = kinvis.bake(torus, str(bake), loop=8, levels=2, atlas_size=256, particles=1500, warmup=10)
    assert summary["kind"] == "surface" and summary["frames"] == 8 and summary["particles"] >= 1500
    manifest = json.loads((bake / "manifest.json").read_text())
    assert manifest["loop"]["frames"] == 8 and manifest["levels"] == 2
    # Lifetimes fit the loop (Sec. V-A) when none is given.
    assert manifest["loop"]["lifetime_steps"] <= 8 + 10
    out = tmp_path / "play.png"
    played = kinvis.play(str(bake), str(out), width=160, height=120)
    assert played["frames"] == 1 and out.read_bytes()[:4] == b"\x89PNG"
    # The command line plays what Python baked.
    cli("play", bake, "-o", tmp_path / "cli.png", "--size", "160x120")
    assert (tmp_path / "cli.png").stat().st_size > 1000
    # Against itself as the reference: every frame identical.
    same = kinvis.play(str(bake), str(tmp_path / "same.mp4"), frames=2, width=64, height=48, reference=str(bake))
    assert same["psnr_db_mean"] >= 99 and same["ssim_mean"] == pytest.approx(1.0)
    with pytest.raises(kinvis.InputError, match=r"^iso=: applies to volume bakes; .* is a surface bake$"):
        kinvis.play(str(bake), str(tmp_path / "iso.png"), iso=0.5)
    assert not (tmp_path / "iso.png").exists()


def test_bake_of_a_volume_array_shades_its_field_and_plays_a_level(tmp_path):
    volume = kinvis.Volume(sphere_field(28))
    bake = tmp_path / "ball.bake"
    summary = kinvis.bake(volume, str(bake), loop=6, volume_size=24, particles=800, warmup=5, scale=1.5, iso="all")
    assert summary["kind"] == "volume"
    manifest = json.loads((bake / "manifest.json").read_text())
    assert manifest["volume"]["field_scale"] == pytest.approx(1.5)
    played = kinvis.play(str(bake), str(tmp_path / "v.mp4"), frames=4, width=96, height=64, iso=[8.0])
    assert played["kind"] == "volume" and played["frames"] == 4
    assert (tmp_path / "v.mp4").read_bytes()[4:8] == b"ftyp"


def test_play_draws_what_the_command_line_draws_with_the_same_options(tmp_path, cli):
    # The keywords and the options are the same rows through the same setter, and the same
    # defaults (the rendering TF render gives the input, the bake's particle size).
    bake = tmp_path / "ball.bake"
    kinvis.bake(kinvis.Volume(sphere_field(24)), str(bake), loop=4, volume_size=20, particles=500, warmup=5)
    kinvis.play(str(bake), str(tmp_path / "py.png"), width=80, height=60, particle_color=(1, 0, 0), density=0.5,
                start_frame=2, orbit=30, volume_opacity=0.5)
    cli("play", bake, "-o", tmp_path / "cli.png", "--size", "80x60", "--particle-color", "1,0,0", "--density", "0.5",
        "--start-frame", "2", "--orbit", "30", "--volume-opacity", "0.5")
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    other = tmp_path / "other.png"
    kinvis.play(str(bake), str(other), width=80, height=60, particle_color=(1, 0, 0), start_frame=2, orbit=30)
    assert other.read_bytes() != (tmp_path / "py.png").read_bytes()


def test_bad_bakes_fail_before_any_work(tmp_path, torus):
    with pytest.raises(kinvis.InputError, match=r"^loop=: 2 is out of range \[4, 4096\] \(an integer\)$"):
        kinvis.bake(torus, str(tmp_path / "b"), loop=2)
    with pytest.raises(kinvis.InputError, match=r"lifetime=: 500: a loop of 8 frames needs lifetimes"):
        kinvis.bake(torus, str(tmp_path / "b"), loop=8, lifetime=500)
    with pytest.raises(kinvis.InputError, match=r"^compression=: 3: expected 1, 2, 4 or 8$"):
        kinvis.bake(torus, str(tmp_path / "b"), compression=3)
    with pytest.raises(TypeError, match=r"bake\(\) got unknown keyword argument\(s\): texture_size"):
        kinvis.bake(torus, str(tmp_path / "b"), texture_size=512)  # the texture is in the bake's atlas
    assert not (tmp_path / "b").exists()
    with pytest.raises(kinvis.InputError):
        kinvis.play(str(tmp_path / "missing.bake"), str(tmp_path / "x.png"))
    assert not (tmp_path / "x.png").exists()


def test_iso_all_bakes_every_level_set_and_a_word_else_is_refused(tmp_path):
    volume = kinvis.Volume(sphere_field(20))
    every = kinvis.bake(volume, str(tmp_path / "all.bake"), loop=4, volume_size=16, particles=300, warmup=0,
                        iso="all")
    assert every["kind"] == "volume"
    ptf = json.loads((tmp_path / "all.bake" / "manifest.json").read_text())["volume"]["ptf"]
    assert min(ptf["weights"]) == 1.0  # weight 1 over the whole value range
    chosen = kinvis.bake(volume, str(tmp_path / "one.bake"), loop=4, volume_size=16, particles=300, warmup=0)
    narrow = json.loads((tmp_path / "one.bake" / "manifest.json").read_text())["volume"]["ptf"]
    assert min(narrow["weights"]) == 0.0  # a peak at the chosen level set
    with pytest.raises(kinvis.InputError, match="iso=: 'most': expected isovalues or 'all'"):
        kinvis.bake(volume, str(tmp_path / "bad.bake"), iso="most")
    assert not (tmp_path / "bad.bake").exists()
