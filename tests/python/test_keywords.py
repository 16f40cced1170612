"""The keyword arguments are the library's one option schema (docs/python.md "Keywords"): every
row is a keyword of the functions it names (or says where Python sets it instead), with the
schema's range or choices enforced under its Python spelling by each of them, listed by help(),
and annotated in the type stubs written from the schema at build time."""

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
BAKE = SIMULATION | {k for k, _ in kinvis.bake_keywords()}
PLAY = {k for k, _ in kinvis.play_keywords()}
# The stubs the build wrote from the schema (python/write_stubs.py), next to the module, and their template.
STUBS = pathlib.Path(kinvis.__file__).parent / "_kinvis.pyi"
TEMPLATE = pathlib.Path(os.environ.get("KINVIS_SOURCE_DIR", pathlib.Path(__file__).parents[2])) / "python/kinvis/_kinvis.pyi.in"
# The explicit arguments of render_video and play (their other keywords are **keywords).
VIDEO_ARGUMENTS = {"frames", "fps"}
# Each function's TypedDict in the stubs.
STUB_CLASSES = {"Volume.load": "RawVolumeKeywords", "Simulation": "SimulationKeywords", "render": "RenderKeywords",
                "render_video": "RenderKeywords", "bake": "BakeKeywords", "play": "PlayKeywords"}


def keyword_rows():
    return [(row, k) for row in SCHEMA for k in row["keywords"]]


def keyword_calls():
    """Every (row, keyword, function) where the function takes the row's keyword."""
    return [(row, k, f) for row, k in keyword_rows() for f in row["functions"]]


def keywords_of(function):
    return {k for row, k, f in keyword_calls() if f == function}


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


def call(function, keyword, value, tmp_path, torus):
    """Gives one keyword to `function`, with nothing else wrong (play: the keywords are checked
    before the bake is read)."""
    given = {keyword: value}
    if function == "render":
        return kinvis.render(torus, **given)
    if function == "render_video":
        return kinvis.render_video(torus, str(tmp_path / "x.mp4"), **given)
    if function == "Simulation":
        return kinvis.Simulation(torus, **given)
    if function == "bake":
        return kinvis.bake(torus, str(tmp_path / "b.bake"), **given)
    if function == "play":
        return kinvis.play(str(tmp_path / "none.bake"), str(tmp_path / "x.png"), **given)
    assert function == "Volume.load", function
    return kinvis.Volume.load(str(tmp_path / "v.raw"), **{"dims": (2, 2, 2), **given})


def nothing_written(tmp_path):
    return not any((tmp_path / name).exists() for name in ("x.mp4", "b.bake", "x.png"))


def ids(v):
    return v if isinstance(v, str) else ""


def test_every_row_is_a_keyword_or_names_where_python_sets_it():
    names = [row["name"] for row in SCHEMA]
    assert len(names) == len(set(names)) and len(names) > 40
    for row in SCHEMA:
        assert bool(row["keywords"]) != bool(row["elsewhere"]), row
        if row["elsewhere"]:
            # "kinvis.set_threads()" or "Simulation.metrics()": a real function of the package.
            owner, _, name = row["elsewhere"].removesuffix("()").rpartition(".")
            assert hasattr(kinvis if owner == "kinvis" else getattr(kinvis, owner), name), row
    # Every keyword is some function's; no two rows give a function the same keyword.
    assert all(row["functions"] for row, _ in keyword_rows())
    for function in STUB_CLASSES:
        keywords = [k for _, k, f in keyword_calls() if f == function]
        assert len(keywords) == len(set(keywords)), function
    assert keywords_of("render_video") == RENDER and keywords_of("render") == RENDER - {"fps"}
    assert keywords_of("Simulation") == SIMULATION
    assert keywords_of("bake") == BAKE and keywords_of("play") == PLAY
    assert {"particles", "parameters", "dtype", "width", "height", "texture_size"} <= RENDER
    assert {"loop", "levels", "atlas_size", "volume_size", "compression", "steps_per_frame", "warmup", "radius",
            "voxel_radius", "fps", "camera", "lifetime", "surface_texture", "texture_length"} <= BAKE
    assert "texture_size" not in BAKE  # the texture is in the bake's atlas
    assert {"frames", "fps", "start_frame", "density", "tracks", "reference", "width", "height", "camera", "orbit",
            "shape", "color", "particle_size", "particle_color", "tf", "iso", "ptf"} <= PLAY


def test_play_takes_renders_rows_where_the_option_is_the_same():
    rows = {(k, f): row["name"] for row, k, f in keyword_calls()}
    for keyword in ("shape", "color", "particle_size", "particle_color", "iso", "ptf", "tf", "camera", "width"):
        assert rows[(keyword, "play")] == rows[(keyword, "render")], keyword
    # Where play means something else, its own row, spelled the same: density is a fraction shown.
    density = next(row for row in SCHEMA if row["name"] == rows[("density", "play")])
    assert density["group"] == "Playback" and density["parameter"] == "density" and density["kind"] == "number"
    assert rows[("density", "Simulation")] == "density"


@pytest.mark.parametrize("row,keyword,function", [c for c in keyword_calls() if c[0]["min"] is not None], ids=ids)
def test_a_number_outside_the_schema_range_is_refused_under_its_keyword(row, keyword, function, tmp_path, torus):
    bad = out_of_range(row)
    with pytest.raises(kinvis.InputError, match=rf"^{keyword}=: ") as error:
        call(function, keyword, bad, tmp_path, torus)
    message = str(error.value)
    assert "out of range" in message or "is not a number" in message, message
    assert "\n" not in message and "--" not in message
    assert nothing_written(tmp_path)


@pytest.mark.parametrize("row,keyword,function", [c for c in keyword_calls() if c[0]["kind"] == "choice"], ids=ids)
def test_a_value_outside_the_schema_choices_is_refused_under_its_keyword(row, keyword, function, tmp_path, torus):
    with pytest.raises(kinvis.InputError, match=rf"^{keyword}=: 'bogus': expected one of {re.escape(', '.join(row['choices']))}$"):
        call(function, keyword, "bogus", tmp_path, torus)
    assert nothing_written(tmp_path)


@pytest.mark.parametrize("row,keyword,function", [c for c in keyword_calls() if c[0]["kind"] in ("flag", "text")],
                         ids=ids)
def test_a_value_of_the_wrong_kind_is_refused_under_its_keyword(row, keyword, function, tmp_path, torus):
    if row["repeatable"]:  # parameters=: a number is no RULE.PARAM=VALUE
        with pytest.raises(kinvis.InputError, match=rf"^{keyword}=: '5': expected RULE.PARAM=VALUE"):
            call(function, keyword, 5, tmp_path, torus)
        return
    with pytest.raises(TypeError, match=rf"^{keyword}=: expected "):
        call(function, keyword, {"a": 1} if row["kind"] == "text" else "yes", tmp_path, torus)
    assert nothing_written(tmp_path)


def test_play_and_volume_load_take_no_simulation_keyword(tmp_path):
    for keyword, value in [("down", (0, 0, -1)), ("owned_box", ((0, 0, 0), (1, 1, 1))), ("particles", 100)]:
        with pytest.raises(TypeError, match=rf"play\(\) got unknown keyword argument\(s\): {keyword}"):
            kinvis.play(str(tmp_path / "none.bake"), str(tmp_path / "x.png"), **{keyword: value})
        with pytest.raises(TypeError, match=rf"Volume.load\(\) got unknown keyword argument\(s\): {keyword}"):
            kinvis.Volume.load(str(tmp_path / "v.raw"), dims=(2, 2, 2), **{keyword: value})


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
    # The stored type as kinvis info prints it is a dtype too.
    (tmp_path / "v16.raw").write_bytes(bytes(range(16)))
    assert kinvis.Volume.load(str(tmp_path / "v16.raw"), dims=(2, 2, 2), dtype="uint16").value_range == (256.0, 3854.0)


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


def test_the_messages_are_the_command_lines_with_the_keyword_spelling(cli, torus, tmp_path):
    never = str(tmp_path / "never")
    calls = {"render": (lambda **k: kinvis.render(torus, **k), ["render", "builtin:torus", "-o", never + ".png"]),
             "bake": (lambda **k: kinvis.bake(torus, never, **k), ["bake", "builtin:torus", "-o", never]),
             "play": (lambda **k: kinvis.play(never, never + ".png", **k), ["play", never, "-o", never + ".png"])}
    for function, keyword, option, value in [
            ("render", "particles", "--particles", 0), ("render", "texture_size", "--texture-size", 32),
            ("render", "shape", "--shape", "blob"), ("render", "width", None, 4), ("bake", "loop", "--loop", 2),
            ("bake", "warmup", "--warmup", 100001), ("bake", "compression", "--compression", 3),
            ("bake", "lifetime", "--lifetime", -1), ("play", "density", "--density", 1.5),
            ("play", "particle_size", "--particle-size", 0.25), ("play", "shape", "--shape", "blob"),
            ("play", "start_frame", "--start-frame", -1)]:
        python_call, command = calls[function]
        with pytest.raises(kinvis.InputError) as error:
            python_call(**{keyword: value})
        python = str(error.value)
        assert python.startswith(keyword + "=: ")
        if option is None:
            assert python == f"{keyword}=: 4 is out of range [8, 8192] (an integer)"
            continue
        result = cli(*command, option, value, check=False)
        assert result.returncode == 2
        line = result.stderr.strip().splitlines()[-1]
        assert line.endswith(python[len(keyword) + 3:]), (line, python)
        assert line.startswith(f"kinvis: {option}: ") or f" {option}: " in line, line
    assert not os.path.exists(never) and not os.path.exists(never + ".png")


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
            "Simulation": kinvis.Simulation.__doc__, "Volume.load": kinvis.Volume.load.__doc__,
            "bake": kinvis.bake.__doc__, "play": kinvis.play.__doc__}
    for row, keyword, function in keyword_calls():
        lines = [l for l in docs[function].splitlines() if l.startswith("  " + keyword + ": ")]
        assert len(lines) == 1, (function, keyword)
        assert row["doc"] in lines[0], (function, lines[0])
        if row["min"] is not None:
            assert f"{row['min']:g}, {row['max']:g}]" in lines[0], lines[0]
    # The functions list no keyword they do not take.
    for function, doc in docs.items():
        listed = {m.group(1) for m in re.finditer(r"^  (\w+): ", doc, re.M)}
        assert listed == keywords_of(function), function


def stub_fields(tree):
    """The TypedDicts of the stubs: class name -> {field: annotation}, with inherited fields."""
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
    tree = ast.parse(STUBS.read_text())
    classes = stub_fields(tree)
    not_options = {"down": "Sequence[float]", "owned_box": "Sequence[Sequence[float]]"}
    for function, name in STUB_CLASSES.items():
        fields = classes[name]
        explicit = VIDEO_ARGUMENTS if function in ("render_video", "play") else set()
        wanted = {k: row["python_type"] for row, k, f in keyword_calls() if f == function and k not in explicit}
        if function in ("Simulation", "render", "render_video", "bake"):
            wanted.update(not_options)
        if function == "render":
            continue  # render_video's TypedDict; render has no fps at all
        assert fields == wanted, (function, set(fields) ^ set(wanted))
    # The explicit arguments are annotated as their rows are (play's may be None: the bake's).
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    for function, optional in [("render_video", False), ("play", True)]:
        annotations = {a.arg: ast.unparse(a.annotation) for a in functions[function].args.args}
        types = {k: row["python_type"] for row, k, f in keyword_calls() if f == function}
        for name in VIDEO_ARGUMENTS:
            assert annotations[name] == (f"Optional[{types[name]}]" if optional else types[name]), (function, name)
        assert ast.unparse(functions[function].args.kwarg.annotation) == f"Unpack[{STUB_CLASSES[function]}]"


def test_the_stub_template_has_no_keyword_field_of_its_own():
    # A new schema row needs no line in the template: the build writes every field.
    text = TEMPLATE.read_text()
    assert text.count("@KEYWORDS@") == 1
    template = stub_fields(ast.parse(text.replace("@KEYWORDS@", "")))
    assert not [name for name in template if name.endswith("Keywords")], template
    assert STUBS.read_text().startswith(text[:text.index("@KEYWORDS@")])
