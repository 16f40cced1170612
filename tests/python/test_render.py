"""kinvis.render and kinvis.render_video."""

import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import kinvis


def orange(image):
    """Pixels of the default particle colour (orange: red well above blue)."""
    rgb = image[..., :3].astype(int)
    return (rgb[..., 0] - rgb[..., 2] > 80) & (rgb[..., 0] > 120)


def test_render_returns_an_rgba_frame_that_shows_the_particles(torus):
    keywords = dict(width=160, height=120, particles=3000, particle_size=3, warmup=5, seed=1)
    image = kinvis.render(torus, **keywords)
    assert image.shape == (120, 160, 4) and image.dtype == np.uint8
    assert (image[..., 3] == 255).all()
    plain = kinvis.render(torus, draw_particles=False, **keywords)
    # The torus is drawn in both; only the particles are orange.
    assert orange(image).sum() > 300
    assert orange(plain).sum() == 0
    assert (np.abs(plain[..., :3].astype(int) - plain[0, 0, :3]).sum(axis=2) > 30).sum() > 2000


def test_render_of_a_volume_from_an_array():
    from conftest import sphere_field
    volume = kinvis.Volume(sphere_field(32))
    image = kinvis.render(volume, iso=9.0, width=128, height=96, particles=800, warmup=3,
                          particle_color=(1.0, 0.5, 0.0), particle_size=4)
    assert orange(image).sum() > 100


def test_bad_render_keywords_raise_before_any_work(torus, tmp_path):
    with pytest.raises(kinvis.InputError, match=r"width=: 4 is out of range \[8, 8192\]"):
        kinvis.render(torus, width=4)
    with pytest.raises(kinvis.InputError, match="shape=: 'blob': expected one of point, perspective"):
        kinvis.render(torus, shape="blob")
    with pytest.raises(TypeError, match="unknown keyword"):
        kinvis.render(torus, colour="direction")
    out = tmp_path / "x.avi"
    with pytest.raises(kinvis.InputError):
        kinvis.render_video(torus, str(out), frames=2)
    assert not out.exists()


def test_render_video_reports_progress_and_writes_a_complete_file(torus, tmp_path):
    out = tmp_path / "t.mp4"
    seen = []
    kinvis.render_video(torus, str(out), frames=6, width=96, height=64, particles=500, warmup=2,
                        progress=lambda done, total: seen.append((done, total)))
    assert seen == [(i, 6) for i in range(1, 7)]
    assert out.stat().st_size > 1000
    assert out.read_bytes()[4:8] == b"ftyp"


def test_ctrl_c_during_render_video_leaves_no_file(tmp_path):
    out = tmp_path / "long.mp4"
    script = textwrap.dedent(f"""
        import os, signal, threading, kinvis
        threading.Timer(1.0, signal.raise_signal, (signal.SIGINT,)).start()
        try:
            kinvis.render_video("builtin:torus", {str(out)!r}, frames=100000, width=64, height=48,
                                particles=300, warmup=0)
        except KeyboardInterrupt:
            print("interrupted", os.path.exists({str(out)!r}))
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                            env=os.environ)
    assert result.stdout.strip() == "interrupted False", result.stderr
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir()]  # no temporary file left beside it either
