"""The keyword arguments are the library's one option schema (docs/python.md "Keywords"): every
row is a keyword (or says where Python sets it instead), with the schema's range or choices
enforced under its Python spelling, listed by help(), and annotated in the type stubs."""

import ast
import math
import os
import pathlib
import re

import numpy as np
import pytest

import kinvis

SCHEMA = kinvis.option_schema()
SIMULATION = {k for k, _ in kinvis.simulation_keywords()}
RENDER = SIMULATION | {k for k, _ in kinvis.render_keywords()}
STUBS = pathlib.Path(os.environ.get("KINVIS_SOURCE_DIR", pathlib.Path(__file__).parents[2])) / "python/kinvis/_kinvis.pyi"
# The explicit arguments of render_video (its other keywords are **keywords).
VIDEO_ARGUMENTS = {"frames", "fps"}


def keyword_rows():
    return [(row, k) for row in SCHEMA for k in row["keywords"]]


def out_of_range(row):
    """A value the row's range refuses: below an inclusive min, at an exclusive one, above the max,
    NaN when the range is the whole line."""
    integer = row["python_type"] == "int"
    lo, hi = row["min"], row["max"]
    if math.isfinite(lo):
        bad = lo if row["min_exclusive"] else lo - 1
    elif math.isfinite(hi):
        bad = hi * 2 + 1
    else:
        return float("nan")
    return int(bad) if integer else float(bad)


def call(keyword, value, tmp_path, torus):
    """Gives one keyword to the call that takes it, with nothing else wrong."""
    if keyword in VIDEO_ARGUMENTS - {"frames"}:
        return kinvis.render_video(torus, str(tmp_path / "x.mp4"), **{keyword: value})
    return kinvis.render(torus, **{keyword: value})


def test_every_row_is_a_keyword_or_names_where_python_sets_it():
    names = [row["name"] for row in SCHEMA]
    assert len(names) == len(set(names)) and len(names) > 40
    for row in SCHEMA:
        assert bool(row["keywords"]) != bool(row["elsewhere"]), row
        if row["elsewhere"]:
            # "kinvis.set_threads()" or "Simulation.metrics()": a real function of the package.
            owner, _, name = row["elsewhere"].removesuffix("()").rpartition(".")
            assert hasattr(kinvis if owner == "kinvis" else getattr(kinvis, owner), name), row
    # render() and render_video() take every keyword; no two rows share one.
    keywords = [k for _, k in keyword_rows()]
    assert len(keywords) == len(set(keywords))
    assert set(keywords) == RENDER
    assert {"particles", "parameters", "dtype", "width", "height", "texture_size"} <= RENDER


@pytest.mark.parametrize("row,keyword", [(r, k) for r, k in keyword_rows() if r["min"] is not None],
                         ids=lambda v: v if isinstance(v, str) else "")
def test_a_number_outside_the_schema_range_is_refused_under_its_keyword(row, keyword, tmp_path, torus):
    bad = out_of_range(row)
    with pytest.raises(kinvis.InputError, match=rf"^{keyword}=: ") as error:
        call(keyword, bad, tmp_path, torus)
    message = str(error.value)
    assert "out of range" in message or "is not a number" in message, message
    assert "\n" not in message and "--" not in message
    assert not (tmp_path / "x.mp4").exists()


@pytest.mark.parametrize("row,keyword", [(r, k) for r, k in keyword_rows() if r["kind"] == "choice"],
                         ids=lambda v: v if isinstance(v, str) else "")
def test_a_value_outside_the_schema_choices_is_refused_under_its_keyword(row, keyword, tmp_path, torus):
    with pytest.raises(kinvis.InputError, match=rf"^{keyword}=: 'bogus': expected one of {re.escape(', '.join(row['choices']))}$"):
        call(keyword, "bogus", tmp_path, torus)


@pytest.mark.parametrize("row,keyword", [(r, k) for r, k in keyword_rows() if r["kind"] in ("flag", "text")],
                         ids=lambda v: v if isinstance(v, str) else "")
def test_a_value_of_the_wrong_kind_is_refused_under_its_keyword(row, keyword, tmp_path, torus):
    if row["repeatable"]:  # parameters=: a number is no RULE.PARAM=VALUE
        with pytest.raises(kinvis.InputError, match=rf"^{keyword}=: '5': expected RULE.PARAM=VALUE"):
            call(keyword, 5, tmp_path, torus)
        return
    with pytest.raises(TypeError, match=rf"^{keyword}=: expected "):
        call(keyword, {"a": 1} if row["kind"] == "text" else "yes", tmp_path, torus)


def test_the_raw_volume_keywords_are_those_of_volume_load(tmp_path):
    raw = [k for row in SCHEMA if row["group"] == "Raw volume input" for k in row["keywords"]]
    assert set(raw) == {"dims", "dtype", "spacing", "header_bytes", "endian"}
    with pytest.raises(kinvis.InputError, match=r"^header_bytes=: -1 is out of range"):
        kinvis.Volume.load(str(tmp_path / "v.raw"), dims=(2, 2, 2), header_bytes=-1)
    with pytest.raises(kinvis.InputError, match=r"^dtype=: 'u7': expected one of u8, i8"):
        kinvis.Volume.load(str(tmp_path / "v.raw"), dims=(2, 2, 2), dtype="u7")
    with pytest.raises(TypeError, match="unknown keyword argument.*iso"):
        kinvis.Volume.load(str(tmp_path / "v.raw"), dims=(2, 2, 2), iso=0.5)
    (tmp_path / "v.raw").write_bytes(bytes(range(8)))
    v = kinvis.Volume.load(str(tmp_path / "v.raw"), dims=[2, 2, 2], spacing=(1.0, 2.0, 3.0), endian="big")
    assert v.shape == (2, 2, 2) and v.spacing == [1.0, 2.0, 3.0] and v.value_range == (0.0, 7.0)


def test_a_raw_volume_path_takes_the_raw_keywords_as_the_command_line_does(tmp_path, torus):
    from conftest import sphere_field
    path = tmp_path / "sphere.raw"
    sphere_field(16).astype(">f4").tofile(path)
    raw = dict(dims=(16, 16, 16), dtype="f32", endian="big", spacing=(1, 1, 1))
    by_path = kinvis.Simulation(str(path), iso=4.0, particles=400, seed=3, **raw)
    loaded = kinvis.Simulation(kinvis.Volume.load(str(path), **raw), iso=4.0, particles=400, seed=3)
    in_memory = kinvis.Simulation(kinvis.Volume(sphere_field(16)), iso=4.0, particles=400, seed=3)
    for sim in (by_path, loaded, in_memory):
        sim.step(3)
    np.testing.assert_array_equal(by_path.positions, loaded.positions)
    np.testing.assert_array_equal(by_path.positions, in_memory.positions)  # the big-endian samples read right
    with pytest.raises(kinvis.InputError, match=r"^dims=: applies to a raw volume file given by its path only"):
        kinvis.Simulation(torus, dims=(16, 16, 16))


def test_the_messages_are_the_command_lines_with_the_keyword_spelling(cli, torus):
    for keyword, option, value in [("particles", "--particles", 0), ("texture_size", "--texture-size", 32),
                                   ("shape", "--shape", "blob"), ("width", None, 4)]:
        with pytest.raises(kinvis.InputError) as error:
            kinvis.render(torus, **{keyword: value})
        python = str(error.value)
        assert python.startswith(keyword + "=: ")
        if option is None:
            assert python == f"{keyword}=: 4 is out of range [8, 8192] (an integer)"
            continue
        result = cli("render", "builtin:torus", "-o", "x.png", option, value, check=False)
        assert result.returncode == 2
        line = result.stderr.strip().splitlines()[-1]
        assert line.endswith(python[len(keyword) + 3:]), (line, python)


def test_python_values_set_the_fields_their_option_texts_set(torus):
    sim = kinvis.Simulation(torus, particles=300, seed=2**64 - 1, rules=[], parameters={"pcd.k": 0.3},
                            prefer=((0.0, 0.0, -1.0), 0.2), density=False)
    assert sim.metrics()["seed"] == 2**64 - 1  # an integer keyword is exact, not a double
    assert sim.rules["pcd"].k == pytest.approx(0.3)
    assert sim.rules["prefer"].enabled and sim.rules["prefer"].k == pytest.approx(0.2)
    assert not sim.rules["density"].enabled
    on = kinvis.Simulation(torus, particles=300, rules="pcd,density", density="on")
    assert on.rules["pcd"].enabled and on.rules["density"].enabled and not on.rules["flock"].enabled
    # None leaves an option at its default.
    assert kinvis.Simulation(torus, particles=300, seed=None, pcd=None).metrics()["seed"] == 1


def test_help_lists_every_keyword_with_its_range_and_doc():
    docs = {"render": kinvis.render.__doc__, "render_video": kinvis.render_video.__doc__,
            "Simulation": kinvis.Simulation.__doc__, "Volume.load": kinvis.Volume.load.__doc__}
    for row, keyword in keyword_rows():
        wanted = ["render_video"]
        if keyword != "fps":
            wanted.append("render")
        if keyword in SIMULATION:
            wanted.append("Simulation")
        if row["group"] == "Raw volume input":
            wanted.append("Volume.load")
        for function in wanted:
            line = next((l for l in docs[function].splitlines() if l.strip().startswith(keyword + ": ")), None)
            assert line is not None, (function, keyword)
            assert row["doc"] in line, (function, line)
            if row["min"] is not None:
                assert f"{row['min']:g}, {row['max']:g}]" in line, line


def stub_fields():
    """The TypedDicts of the stubs: class name -> {field: annotation}, with inherited fields."""
    tree = ast.parse(STUBS.read_text())
    classes = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and any(ast.unparse(b) == "TypedDict" or ast.unparse(b) in classes
                                                  for b in node.bases):
            fields = {}
            for base in node.bases:
                fields.update(classes.get(ast.unparse(base), {}))
            for item in node.body:
                if isinstance(item, ast.AnnAssign):
                    fields[item.target.id] = ast.unparse(item.annotation)
            classes[node.name] = fields
    return classes


def test_the_stubs_annotate_every_keyword_with_the_schema_type():
    classes = stub_fields()
    render, simulation, raw = classes["RenderKeywords"], classes["SimulationKeywords"], classes["RawVolumeKeywords"]
    not_options = {"down", "owned_box"}
    for row, keyword in keyword_rows():
        if keyword in VIDEO_ARGUMENTS:
            continue
        assert render.get(keyword) == row["python_type"], (keyword, render.get(keyword), row["python_type"])
        if keyword in SIMULATION:
            assert keyword in simulation, keyword
        if row["group"] == "Raw volume input":
            assert keyword in raw, keyword
    # And no field the schema does not have.
    assert set(render) - not_options == RENDER - VIDEO_ARGUMENTS
    assert set(simulation) - not_options == SIMULATION
    # The explicit arguments are annotated as their rows are.
    tree = ast.parse(STUBS.read_text())
    video = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "render_video")
    annotations = {a.arg: ast.unparse(a.annotation) for a in video.args.args}
    types = {k: row["python_type"] for row, k in keyword_rows()}
    for name in VIDEO_ARGUMENTS:
        assert annotations[name] == types[name], name
