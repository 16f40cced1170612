"""The scripts in examples/ run on small data and make what they say."""

import os
import subprocess
import sys

import pytest

EXAMPLES = os.path.join(os.environ.get("KINVIS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")), "examples")


def run(name, *args):
    result = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args, "--quick"],
                            capture_output=True, text=True, timeout=300, env=os.environ)
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_mesh_loop(tmp_path):
    out = run("mesh_loop.py", "--out", str(tmp_path))
    assert "pcd_alignment" in out
    for name in ("before.png", "after.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_nifti_to_mp4(tmp_path):
    pytest.importorskip("nibabel")
    movie = tmp_path / "scan.mp4"
    out = run("nifti_to_mp4.py", "--out", str(movie))
    assert "wrote" in out and movie.read_bytes()[4:8] == b"ftyp"


def test_vtk_round_trip(tmp_path):
    vtk = pytest.importorskip("vtk")
    path = tmp_path / "p.vtp"
    run("vtk_round_trip.py", "--out", str(path))
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    assert reader.GetOutput().GetNumberOfPoints() == 1000
    assert reader.GetOutput().GetPointData().GetArray("Age") is not None
