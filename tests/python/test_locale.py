"""kinvis in a Python that has set a locale whose decimal separator is a comma (as a German or
French session does with locale.setlocale(locale.LC_ALL, "")): files, keywords and outputs read
and write "0.5" exactly as in the C locale, and the program's own locale is left as it set it.
Each run is a fresh interpreter, so the locale never reaches the other tests."""

import json
import os
import subprocess
import sys

# Loads three volume headers with fractional spacing, reads a transfer function and options with
# fractions, simulates, renders and bakes; prints what came out as JSON.
SCRIPT = r"""
import hashlib, json, locale, os, sys
import numpy as np
locale.setlocale(locale.LC_ALL, sys.argv[1])
import kinvis

out = sys.argv[2]
samples = (np.arange(12 * 12 * 12) % 200).astype(np.uint8)
samples.tofile(os.path.join(out, "v.raw"))
with open(os.path.join(out, "v.mhd"), "w") as f:
    f.write("ObjectType = Image\nNDims = 3\nDimSize = 12 12 12\nElementSpacing = 0.5 1.25 2\n"
            "Offset = 0.5 0 0\nElementType = MET_UCHAR\nElementDataFile = v.raw\n")
with open(os.path.join(out, "v.nhdr"), "w") as f:
    f.write("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 12 12 12\nspacings: 0.5 1.25 2\n"
            "encoding: raw\ndata file: v.raw\n")
with open(os.path.join(out, "v.vtk"), "wb") as f:
    f.write(b"# vtk DataFile Version 3.0\nv\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 12 12 12\n"
            b"SPACING 0.5 1.25 2\nORIGIN 0.5 0 0\nPOINT_DATA 1728\nSCALARS s unsigned_char 1\n"
            b"LOOKUP_TABLE default\n" + samples.tobytes())
with open(os.path.join(out, "tf.txt"), "w") as f:
    f.write("0 0 0 0 0\n0.35 0.9 0.6 0.2 0.05\n1 1 1 1 0.5\n")

result = {"decimal_point": locale.localeconv()["decimal_point"]}
for name in ("v.mhd", "v.nhdr", "v.vtk"):
    v = kinvis.Volume.load(os.path.join(out, name))
    result[name] = [v.spacing, v.origin]

digest = lambda a: hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()
sim = kinvis.Simulation("builtin:torus?R=1&r=0.4", particles=600, seed=3, speed=0.015, flock_radius=2.25)
sim.rules["pcd"].k = 0.25
sim.step(5)
result["simulation"] = digest(sim.positions)
result["rule"] = repr(sim.rules["pcd"])
image = kinvis.render("builtin:torus?R=1&r=0.4", width=96, height=72, particles=800, warmup=3,
                      particle_size=2.5, color_smoothing=0.25, camera="az=30.5,el=20")
result["render"] = digest(image)
volume_image = kinvis.render(os.path.join(out, "v.mhd"), width=64, height=48, particles=200, warmup=2,
                             iso="100.5", tf=os.path.join(out, "tf.txt"), volume_step=0.75)
result["volume render"] = digest(volume_image)
bake = os.path.join(out, "bake")
kinvis.bake("builtin:torus?R=1&r=0.4", bake, loop=4, levels=1, atlas_size=256, particles=300, warmup=2,
            radius=0.35, fps=12.5)
with open(os.path.join(bake, "manifest.json")) as f:
    result["manifest"] = f.read()
result["schema"] = [(r["name"], r.get("default")) for r in kinvis.option_schema()]
result["after"] = [locale.localeconv()["decimal_point"], locale.str(0.5)]
print(json.dumps(result))
"""


def run(tmp_path, name):
    out = tmp_path / name
    out.mkdir()
    done = subprocess.run([sys.executable, "-c", SCRIPT, name, str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def without_timings(value):
    """The manifest less its timings (keys ending in "seconds"), which differ from run to run."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if not k.endswith("seconds")}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def test_a_comma_locale_changes_nothing_kinvis_reads_or_writes(tmp_path):
    classic = run(tmp_path, "C")
    german = run(tmp_path, "de_DE.UTF-8")
    # The German run did have a comma for its numbers, before kinvis and after it.
    assert classic["decimal_point"] == "."
    assert german["decimal_point"] == ","
    assert german["after"] == [",", "0,5"]
    for name in ("v.mhd", "v.nhdr", "v.vtk"):
        assert german[name][0] == [0.5, 1.25, 2.0], name
    assert german["v.mhd"][1] == [0.5, 0.0, 0.0]
    assert "0.25" in german["rule"]
    for key in ("v.mhd", "v.nhdr", "v.vtk", "simulation", "rule", "render", "volume render", "schema"):
        assert german[key] == classic[key], key
    assert without_timings(json.loads(german["manifest"])) == without_timings(json.loads(classic["manifest"]))
    assert "12.5" in german["manifest"]
