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


def test_bad_bakes_fail_before_any_work(tmp_path, torus):
    with pytest.raises(kinvis.InputError, match="loop=: 2: expected 4 to 4096 frames"):
        kinvis.bake(torus, str(tmp_path / "b"), loop=2)
    with pytest.raises(kinvis.InputError, match=r"lifetime=: 500: a loop of 8 frames needs lifetimes"):
        kinvis.bake(torus, str(tmp_path / "b"), loop=8, lifetime=500)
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
