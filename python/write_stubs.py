"""Writes the type stubs of kinvis._kinvis (_kinvis.pyi) from their template at build time: the
keyword TypedDicts come from the library's option schema (kinvis.option_schema()), one field per
keyword of each function, annotated with the row's python_type (docs/python.md "Keywords").

Usage: write_stubs.py TEMPLATE OUTPUT, with the built package importable (PYTHONPATH)."""

import os
import sys

# The built package (PYTHONPATH), not the source tree's beside this script.
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(os.path.abspath(__file__))]
import kinvis  # noqa: E402

# Keywords of Simulation (and of the calls built on it) that are no job option.
NOT_OPTIONS = {"down": "Sequence[float]", "owned_box": "Sequence[Sequence[float]]"}
# Explicit arguments of render_video and play (annotated in the template), not **keywords.
ARGUMENTS = {"render_video": {"frames", "fps"}, "play": {"frames", "fps"}}

# Each TypedDict: its base, the function whose keywords it holds, and the functions whose
# keywords its base already holds.
CLASSES = [
    ("RawVolumeKeywords", "TypedDict", "Volume.load", []),
    ("SimulationKeywords", "RawVolumeKeywords", "Simulation", ["Volume.load"]),
    ("RenderKeywords", "SimulationKeywords", "render_video", ["Simulation"]),
    ("BakeKeywords", "SimulationKeywords", "bake", ["Simulation"]),
    ("PlayKeywords", "TypedDict", "play", []),
]


def keywords(schema, function):
    return {k: row["python_type"] for row in schema if function in row["functions"] for k in row["keywords"]}


def typed_dicts(schema):
    out = []
    for name, base, function, inherited in CLASSES:
        have = set()
        for f in inherited:
            have |= set(keywords(schema, f))
        skip = have | ARGUMENTS.get(function, set())
        fields = {k: t for k, t in keywords(schema, function).items() if k not in skip}
        if function == "Simulation":
            fields.update(NOT_OPTIONS)
        out.append(f"class {name}({base}, total=False):")
        out.extend(f"    {k}: {t}" for k, t in fields.items())
        out.append("")
    return "\n".join(out).rstrip() + "\n"


def main(template, output):
    with open(template) as f:
        text = f.read()
    assert text.count("@KEYWORDS@") == 1, template
    text = text.replace("@KEYWORDS@\n", typed_dicts(kinvis.option_schema()))
    temporary = output + ".tmp"
    with open(temporary, "w") as f:
        f.write(text)
    os.replace(temporary, output)


if __name__ == "__main__":
    main(*sys.argv[1:])
