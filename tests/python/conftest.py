"""Shared fixtures of the Python package tests (run by CTest: PYTHONPATH is the build tree's
python/ directory, KINVIS_EXE the command-line program)."""

import os
import subprocess

import numpy as np
import pytest

import kinvis


@pytest.fixture
def cli():
    """Runs the kinvis program with arguments; returns the CompletedProcess (text output)."""
    exe = os.environ.get("KINVIS_EXE", "kinvis")

    def run(*args, check=True):
        result = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
        if check and result.returncode != 0:
            raise AssertionError(f"kinvis {' '.join(map(str, args))} failed: {result.stderr}")
        return result

    return run


def sphere_field(n=32, spacing=(1.0, 1.0, 1.0), radius=0.35):
    """A (Z, Y, X) float32 array whose level sets are ellipsoids: distance from the centre of a
    box of n samples per axis, in world units (so anisotropic spacing keeps them round)."""
    axes = [(np.arange(n) - (n - 1) / 2) * s for s in spacing]
    z, y, x = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    return np.sqrt(x * x + y * y + z * z).astype(np.float32)


def icosphere(subdivisions=2):
    """Vertices (float32) and faces (int64) of a unit icosphere, no duplicate vertices."""
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
         (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9),
         (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    verts = [np.array(p, dtype=np.float64) / np.linalg.norm(p) for p in v]
    faces = list(f)
    for _ in range(subdivisions):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = verts[a] + verts[b]
                verts.append(m / np.linalg.norm(m))
                cache[key] = len(verts) - 1
            return cache[key]

        new = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return np.array(verts, dtype=np.float32), np.array(faces, dtype=np.int64)


@pytest.fixture
def torus():
    return kinvis.builtin("torus?R=1&r=0.4")
