"""Every public function of the Python module against wrong arguments (issue 24, item 7).

For every function (`morphkit.__all__`'s calls and morphkit.dask.run) and every argument it takes, the
explicit parameters and every keyword of the option table (`morphkit._morphkit.option_table()`) that
the function accepts, a set of wrong values is passed: None where it is not allowed, the wrong type
(str, list, dict, bytes, object()), bool for a number, NaN, +-inf, -1, 0 where positive is required,
10**30 and 10**400 (beyond int64 and double), 2.5 for an integer, NUL bytes in every path and name,
an empty string, a missing path, a folder for a file and a file for a folder, values outside the
table's range. Each must raise a subclass of morphkit.Error of the expected kind (UsageError for an
argument, InputError for a file that cannot be read, OutputError for an output that cannot be
written) whose option, message or file names the argument, never a pybind11 TypeError,
RuntimeError, ValueError or OverflowError, and leave the output folder empty. The JSON-depth cases
run in a child process (a crash there must not take pytest with it). COUNTS records how many
functions x arguments x values were checked (docs/testing.md quotes them).
"""

import json
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import morphkit
import morphkit.dask

U, I, O = morphkit.UsageError, morphkit.InputError, morphkit.OutputError
NAN, INF = float("nan"), float("inf")
TABLE = morphkit._morphkit.option_table()
FLAG, INTEGER, NUMBER, CHOICE, TEXT, PATH, PATHLIST, INTERVAL = range(8)
NUL = "bad\0name"

QUAD = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=np.float32)
FACES = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64)


def obj_text(positions):
    return "".join(f"v {x} {y} {z}\n" for x, y, z in positions) + "f 1 2 3\nf 1 3 4\n"


class Env:
    """The files every case starts from, in one folder: a quad and one target as OBJ, a .glb with
    clips, a rig file, a rename map, a manifest; `out` is where outputs go and must stay empty."""

    def __init__(self, root):
        self.root = root
        self.neutral = root / "neutral.obj"
        self.neutral.write_text(obj_text(QUAD))
        self.up = root / "up.obj"
        self.up.write_text(obj_text(QUAD + [0, 0, 0.25]))
        self.glb = root / "face.glb"
        morphkit.build(self.neutral, {"up": self.up}, self.glb, frames=4)
        self.rig = root / "face.rig.json"
        self.rig.write_text(json.dumps({"neutral": "neutral.obj", "targets": ["up.obj"]}))
        self.map = root / "map.json"
        self.map.write_text(json.dumps({"up": "raised"}))
        self.manifest = root / "m.jsonl"
        self.manifest.write_text(json.dumps({"command": "build", "neutral": "neutral.obj",
                                             "targets": ["up.obj"], "output": "batch-out/b.glb"}) + "\n")
        self.folder = root / "folder"
        self.folder.mkdir()
        self.folder_glb = root / "folder.glb"  # a folder named like an output
        self.folder_glb.mkdir()
        self.missing = root / "missing.obj"
        self.out = root / "out"
        self.out.mkdir()
        self.arrays = {"positions": QUAD, "faces": FACES}
        self.inputs = {p: p.read_bytes() for p in root.iterdir() if p.is_file()}


@pytest.fixture(scope="module")
def env(tmp_path_factory):
    return Env(tmp_path_factory.mktemp("arguments"))


# Wrong values shared by many arguments: (label, value, kinds the error may be).
TYPES = [("int", 1, (U,)), ("float", 2.5, (U,)), ("bool", True, (U,)), ("list", [1], (U,)), ("dict", {}, (U,)),
         ("bytes", b"x", (U,)), ("object", object(), (U,))]


def path_values(env, kind):
    """Wrong values for a path: kind "in" (a file read), "out" (a file written), "dir" (a folder
    read), "outdir" (a folder written)."""
    values = TYPES + [("None", None, (U,)), ("NUL", str(env.root / NUL), (U,)), ("empty", "", (U,))]
    if kind == "in":
        values += [("missing", env.missing, (I,)), ("folder", env.folder, (I,))]
    elif kind == "dir":
        values += [("missing", env.root / "no-such-folder", (I,)), ("file", env.neutral, (I,))]
    elif kind == "out":
        values += [("folder", env.folder_glb, (O,)), ("no parent", env.root / "no-such" / "x.glb", (O,)),
                   ("an input", env.neutral, (U,))]
    elif kind == "outdir":
        values += [("file", env.neutral, (O, U))]
    return values


def name_values(allow_none=True, allow_int=False):
    """Wrong values for a name (a mesh, clip, target or glTF node name)."""
    values = [v for v in TYPES if not (allow_int and v[0] == "int")]
    values += [("NUL", NUL, (U,))] + ([] if allow_none else [("None", None, (U,))])
    if allow_int:
        values += [("-1", -1, (U, I)), ("10**30", 10 ** 30, (U, I))]
    return values


def number_values(integer=False, positive=True, zero_ok=False):
    values = [("str", "3", (U,)), ("bool", True, (U,)), ("list", [1], (U,)), ("dict", {}, (U,)),
              ("bytes", b"1", (U,)), ("object", object(), (U,)), ("None", None, (U,)), ("NaN", NAN, (U,)),
              ("inf", INF, (U,)), ("-inf", -INF, (U,)), ("-1", -1, (U,)), ("10**400", 10 ** 400, (U,))]
    if positive and not zero_ok:
        values += [("0", 0, (U,))]
    if integer:
        values += [("2.5", 2.5, (U,)), ("10**30", 10 ** 30, (U,))]
    return values


def flag_values():
    return [("str", "yes", (U,)), ("int", 1, (U,)), ("float", 1.0, (U,)), ("list", [True], (U,)), ("None", None, (U,)),
            ("bytes", b"1", (U,)), ("object", object(), (U,))]


def row_values(env, row):
    """Wrong values for an option-table row, from its type and range (None means "not given" for a
    keyword of the table, so it is not among them)."""
    t = row["type"]
    if t == FLAG:
        return [v for v in flag_values() if v[0] != "None"]
    if t in (INTEGER, NUMBER):
        values = [("str", "3", (U,)), ("bool", True, (U,)), ("list", [1], (U,)), ("dict", {}, (U,)),
                  ("bytes", b"1", (U,)), ("object", object(), (U,)), ("NaN", NAN, (U,)), ("inf", INF, (U,)),
                  ("-inf", -INF, (U,)), ("10**400", 10 ** 400, (U,)), ("-10**400", -(10 ** 400), (U,)),
                  ("below min", row["min"] - 1 if row["min"] > -1e300 else -INF, (U,)), ("-1", -1, (U,))]
        if row["max"] < 1e300:
            values.append(("above max", row["max"] * 2 + 1, (U,)))
        if t == INTEGER:
            values += [("2.5", 2.5, (U,)), ("10**30", 10 ** 30, (U,))]
        if row["min"] <= -1:
            values = [v for v in values if v[0] != "-1"]
        return values
    if t == CHOICE:
        return [("unknown", "nope", (U,)), ("empty", "", (U,)), ("NUL", row["choices"][0] + "\0", (U,)),
                ("int", 1, (U,)), ("list", [row["choices"][0]], (U,)), ("bytes", row["choices"][0].encode(), (U,)),
                ("object", object(), (U,))]
    if t == TEXT:
        return [("NUL", NUL, (U,)), ("int", 1, (U,)), ("list", ["x"], (U,)), ("bytes", b"x", (U,)),
                ("object", object(), (U,))]
    if t == PATH:
        # A path a row {needs} (capture_map without captures) may be refused for that; a timeline may
        # also be a dict (the file's JSON, then checked as a timeline).
        return [(label, v, (U, I) if label in ("missing", "folder") or (row["name"] == "timeline" and label == "dict")
                 else kinds) for label, v, kinds in path_values(env, "in") if label != "None"]
    if t == PATHLIST:
        return [("NUL", str(env.root / NUL), (U,)), ("list NUL", [str(env.root / NUL)], (U,)),
                ("int", 1, (U,)), ("list int", [1], (U,)), ("dict", {}, (U,)), ("bytes", b"x", (U,)),
                ("list bytes", [b"x"], (U,)), ("empty", "", (U,)), ("missing", env.missing, (I, U)),
                ("folder", env.folder, (I, U))]
    if t == INTERVAL:
        return [("str", "1:2", (U,)), ("one", (1,), (U,)), ("three", (1, 2, 3), (U,)), ("NaN", (NAN, 1), (U,)),
                ("inf", (0, INF), (U,)), ("bool", (True, 2), (U,)), ("strs", ("a", "b"), (U,)), ("int", 5, (U,)),
                ("10**400", (0, 10 ** 400), (U,))]
    raise AssertionError(f"row type {t} has no wrong values here")


def rows(which):
    return [row for row in TABLE if which(row)]


def arguments(env):
    """(function, argument, call(value), values): every argument of every public function."""
    e = env
    out = str(e.out / "x.glb")
    cases = []

    def add(function, argument, call, values):
        cases.append((function, argument, call, values))

    # build(), from files and from arrays
    add("build", "neutral", lambda v: morphkit.build(v, {"up": e.up}, out),
        [(label, v, (U, I) if label == "dict" else kinds) for label, v, kinds in path_values(e, "in")])
    add("build", "targets", lambda v: morphkit.build(e.neutral, v, out),
        [("None", None, (U,)), ("int", 1, (U,)), ("object", object(), (U,)), ("bytes", b"x", (U,)),
         ("name NUL", {NUL: e.up}, (U,)), ("name int", {1: e.up}, (U,)), ("name empty", {"": e.up}, (U,)),
         ("value None", {"up": None}, (U,)), ("value int", {"up": 1}, (U,)),
         ("value NUL", {"up": str(e.root / NUL)}, (U,)), ("value empty", {"up": ""}, (U,)),
         ("value missing", {"up": e.missing}, (I,)), ("value folder", {"up": e.folder}, (I,)),
         ("pair of three", [("a", e.up, 1)], (U,)), ("list NUL", [str(e.root / NUL)], (U,))])
    add("build", "output", lambda v: morphkit.build(e.neutral, {"up": e.up}, v),
        [x for x in path_values(e, "out") if x[0] != "None"])
    add("build", "name", lambda v: morphkit.build(e.neutral, {"up": e.up}, out, name=v), name_values())
    add("build", "targets_dir", lambda v: morphkit.build(e.neutral, {}, out, targets_dir=v),
        [x for x in path_values(e, "dir") if x[0] != "None"] + [("list NUL", [str(e.root / NUL)], (U,))])
    add("build", "exclude", lambda v: morphkit.build(e.neutral, {}, out, targets_dir=e.root, exclude=v),
        [("int", 1, (U,)), ("list int", [1], (U,)), ("NUL", NUL, (U,)), ("list NUL", [NUL], (U,)),
         ("object", object(), (U,)), ("bytes", b"x", (U,)), ("dict", {"a": 1}, (U,))])
    add("build", "report", lambda v: morphkit.build(e.neutral, {"up": e.up}, out, report=v),
        [x for x in path_values(e, "out") if x[0] != "None"] + [("the output", out, (U,))])
    for row in rows(lambda r: "build" in r["commands"]):
        add("build", row["name"], lambda v, n=row["name"]: morphkit.build(e.neutral, {"up": e.up}, out, **{n: v}),
            row_values(e, row))
    deep = []
    for _ in range(100000):
        deep = [deep]
    add("build", "timeline", lambda v: morphkit.build(e.neutral, {"up": e.up}, out, timeline=v),
        [("object", {"clips": object()}, (U,)), ("NaN", {"fps": NAN, "clips": []}, (U,)),
         ("100000 deep", {"clips": deep}, (U,)), ("bytes key", {b"clips": []}, (U,)),
         ("no clips", {"fps": 24}, (I,)), ("unknown target", {"clips": [{"name": "c", "keys": [
             {"time": 0, "weights": {"nobody": 1}}]}]}, (I,))])
    arrays = lambda **kw: dict(e.arrays, **kw)  # noqa: E731
    add("build(arrays)", "neutral", lambda v: morphkit.build(v, {"up": QUAD}, out),
        [("positions None", arrays(positions=None), (I,)), ("positions str", arrays(positions="x"), (I,)),
         ("positions NaN", arrays(positions=QUAD * NAN), (I,)), ("faces 2.5", arrays(faces=FACES + 0.5), (I,)),
         ("faces -1", arrays(faces=FACES - 1), (I,)), ("faces 10**30", arrays(faces=FACES * 10 ** 15), (I,)),
         ("unknown key", arrays(colour=1), (U,)), ("materials int", arrays(materials=[1]), (U,)),
         ("material name int", arrays(materials=[{"name": 1}]), (U,)),
         ("material name NUL", arrays(materials=[NUL]), (U,)),
         ("material color str", arrays(materials=[{"name": "m", "color": "red"}]), (U,)),
         ("material color NaN", arrays(materials=[{"name": "m", "color": [NAN, 0, 0]}]), (I,)),
         ("material texture int", arrays(materials=[{"name": "m", "texture": 1}]), (U,)),
         ("material texture NUL", arrays(materials=[{"name": "m", "texture": str(e.root / NUL)}]), (U,)),
         ("material unknown key", arrays(materials=[{"name": "m", "shine": 1}]), (U,)),
         ("face_materials 5", arrays(face_materials=np.array([5, 5])), (I,))])
    add("build(arrays)", "targets", lambda v: morphkit.build(e.arrays, v, out),
        [("name NUL", {NUL: QUAD}, (U,)), ("name int", {1: QUAD}, (U,)), ("name empty", {"": QUAD}, (U,)),
         ("value None", {"up": None}, (I,)), ("value str", {"up": "x"}, (U,)), ("value NaN", {"up": QUAD * NAN}, (I,)),
         ("wrong count", {"up": QUAD[:3]}, (I,)), ("indices 2.5", {"up": {"indices": [0.5], "deltas": [[0, 0, 1]]}}, (I,)),
         ("indices -1", {"up": {"indices": [-1], "deltas": [[0, 0, 1]]}}, (I,)),
         ("indices out of range", {"up": {"indices": [9], "deltas": [[0, 0, 1]]}}, (I,)),
         ("unknown key", {"up": {"offsets": QUAD}}, (U,))])
    add("build(arrays)", "targets_dir", lambda v: morphkit.build(e.arrays, {}, out, targets_dir=v),
        [("a folder", e.root, (U,))])

    # build_rig()
    add("build_rig", "rig", lambda v: morphkit.build_rig(v, out), path_values(e, "in"))
    add("build_rig", "output", lambda v: morphkit.build_rig(e.rig, v),
        [x for x in path_values(e, "out") if x[0] != "None"])
    add("build_rig", "name", lambda v: morphkit.build_rig(e.rig, out, name=v), name_values())
    for row in rows(lambda r: r["rig_override"]):
        add("build_rig", row["name"], lambda v, n=row["name"]: morphkit.build_rig(e.rig, out, **{n: v}),
            row_values(e, row))
    add("build_rig", "quantize", lambda v: morphkit.build_rig(e.rig, out, quantize=v),
        [("held by the rig file", True, (U,))])

    # inspect(), sample(), validate(): a source (a path or bytes) and the limits
    def source_values(extra=()):
        values = [v for v in path_values(e, "in") if v[0] != "bytes"]
        return values + [("not glTF bytes", b"x", (I,)), ("bytearray", bytearray(b"{"), (I,))] + list(extra)

    def limit_rows(command):  # the limits the table says bound `command`
        return rows(lambda r: r["limit"] and command in r["commands"])
    add("inspect", "source", lambda v: morphkit.inspect(v), source_values())
    add("sample", "source", lambda v: morphkit.sample(v), source_values())
    add("sample", "clip", lambda v: morphkit.sample(e.glb, clip=v),
        [x for x in name_values() if x[0] != "int"] + [("int", 1, (U,)), ("unknown", "nope", (U,)), ("empty", "", (U,))])
    add("sample", "fps", lambda v: morphkit.sample(e.glb, fps=v), [x for x in number_values() if x[0] != "None"])
    # (a file the validator reads and finds broken is not an exception: its entry says so)
    add("validate", "sources", lambda v: morphkit.validate(v),
        [x for x in source_values() if x[0] != "bytearray"] + ([("none given", [], (U,)), ("list NUL", [str(e.root / NUL)], (U,)), ("list int", [1], (U,))]))
    add("validate", "warnings_as_errors", lambda v: morphkit.validate(e.glb, warnings_as_errors=v), flag_values())
    for function, call in (("inspect", lambda **kw: morphkit.inspect(e.glb, **kw)),
                           ("sample", lambda **kw: morphkit.sample(e.glb, **kw)),
                           ("validate", lambda **kw: morphkit.validate(e.glb, **kw))):
        for row in limit_rows(function):
            add(function, row["name"], lambda v, n=row["name"], c=call: c(**{n: v}), row_values(e, row))

    # extract(), animate(), targets()
    outdir = str(e.out / "x")
    mesh_values = name_values(allow_int=True) + [("unknown", "nope", (U, I))]
    scale_values = [x for x in number_values()]
    add("extract", "source", lambda v: morphkit.extract(v, outdir), source_values())
    add("extract", "output_dir", lambda v: morphkit.extract(e.glb, v),
        [x for x in path_values(e, "outdir") if x[0] != "None"])
    add("extract", "mesh", lambda v: morphkit.extract(e.glb, outdir, mesh=v), mesh_values)
    add("extract", "scale", lambda v: morphkit.extract(e.glb, outdir, scale=v), scale_values)
    for row in limit_rows("extract"):
        add("extract", row["name"], lambda v, n=row["name"]: morphkit.extract(e.glb, outdir, **{n: v}),
            row_values(e, row))

    add("animate", "source", lambda v: morphkit.animate(v, out, frames=3, replace_clips=True), source_values())
    add("animate", "output", lambda v: morphkit.animate(e.glb, v, frames=3, replace_clips=True),
        [x for x in path_values(e, "out") if x[0] not in ("None", "an input")] + [("the input", e.glb, (U,))])
    add("animate", "mesh", lambda v: morphkit.animate(e.glb, out, mesh=v, frames=3, replace_clips=True), mesh_values)
    add("animate", "replace_clips", lambda v: morphkit.animate(e.glb, out, replace_clips=v, frames=3), flag_values())
    for row in rows(lambda r: "animate" in r["commands"]):
        add("animate", row["name"], lambda v, n=row["name"]: morphkit.animate(e.glb, out, replace_clips=True, **{n: v}),
            row_values(e, row))

    t = lambda source=e.glb, **kw: morphkit.targets(source, out, **kw)  # noqa: E731
    keep = {"rename": {"up": "raised"}}
    pair_values = [("None value", {"a": None}, (U,)), ("int", 1, (U,)), ("str", "a=b", (U,)), ("object", object(), (U,)),
                   ("name NUL", {NUL: e.up}, (U,)), ("name int", {1: e.up}, (U,)), ("name empty", {"": e.up}, (U,)),
                   ("value NUL", {"new": str(e.root / NUL)}, (U,)), ("value int", {"new": 1}, (U,)),
                   ("pair of three", [("a", "b", "c")], (U,))]
    file_pairs = [("missing", {"new": e.missing}, (I,)), ("folder", {"new": e.folder}, (I,))]
    add("targets", "source", lambda v: t(v, **keep), source_values())
    add("targets", "output", lambda v: morphkit.targets(e.glb, v, **keep),
        [x for x in path_values(e, "out") if x[0] not in ("None", "an input")] + [("the input", e.glb, (U,))])
    add("targets", "mesh", lambda v: t(mesh=v, **keep), mesh_values)
    add("targets", "add", lambda v: t(add=v), pair_values + file_pairs)
    add("targets", "replace", lambda v: t(replace={"up": v} if not isinstance(v, dict) else v),
        [("None", None, (U,)), ("int", 1, (U,)), ("NUL", str(e.root / NUL), (U,)), ("empty", "", (U,)),
         ("missing", e.missing, (I,)), ("folder", e.folder, (I,)), ("name NUL", {NUL: e.up}, (U,))])
    add("targets", "remove", lambda v: t(remove=v),
        [("None", None, (U,)), ("int", 1, (U,)), ("list int", [1], (U,)), ("NUL", NUL, (U,)), ("list NUL", [NUL], (U,)),
         ("object", object(), (U,)), ("bytes", b"up", (U,)), ("unknown", ["nope"], (U, I))])
    add("targets", "rename", lambda v: t(rename=v),
        [("None value", {"up": None}, (U,)), ("int", 1, (U,)), ("NUL", {"up": NUL}, (U,)), ("old NUL", {NUL: "x"}, (U,)),
         ("value int", {"up": 1}, (U,)), ("empty", {"up": ""}, (U,)), ("object", object(), (U,))])
    add("targets", "rename_maps", lambda v: t(rename_maps=v),
        [x for x in path_values(e, "in") if x[0] != "None"] + [("None", None, (U,)), ("list NUL", [str(e.root / NUL)], (U,))])
    add("targets", "reorder", lambda v: t(reorder=v),
        [("str", "up", (U,)), ("int", 1, (U,)), ("list int", [1], (U,)), ("NUL", [NUL], (U,)), ("object", object(), (U,)),
         ("unknown", ["nope"], (U, I)), ("empty", [], (U,))])
    add("targets", "scale", lambda v: t(scale=v, **keep), scale_values)
    add("targets", "combine", lambda v: t(combine=v),
        [("int", 1, (U,)), ("weight str", {"new": {"up": "x"}}, (U,)), ("weight NaN", {"new": {"up": NAN}}, (U,)),
         ("weight inf", {"new": {"up": INF}}, (U,)), ("weight 10**400", {"new": {"up": 10 ** 400}}, (U,)),
         ("name NUL", {NUL: {"up": 1}}, (U,)), ("target NUL", {"new": {NUL: 1}}, (U,)), ("empty", {"new": {}}, (U,)),
         ("object", object(), (U,)), ("list int", [1], (U,)), ("spec NUL", ["new=1*up\0"], (U,))])
    add("targets", "add_visemes", lambda v: t(add_visemes=v),
        [("int", 1, (U,)), ("list", ["oculus"], (U,)), ("NUL", "oculus\0", (U,)), ("unknown", "nope", (U,)),
         ("object", object(), (U,)), ("empty", "", (U,))])
    for row in limit_rows("targets"):
        add("targets", row["name"], lambda v, n=row["name"]: t(**keep, **{n: v}), row_values(e, row))

    # batch() and morphkit.dask.run()
    b = lambda **kw: morphkit.batch(e.manifest, **kw)  # noqa: E731
    add("batch", "manifest", lambda v: morphkit.batch(v), path_values(e, "in") + [("list of int", [1], (U,))])
    add("batch", "jobs", lambda v: b(jobs=v), number_values(integer=True, zero_ok=True) + [("2000", 2000, (U,))])
    add("batch", "force", lambda v: b(force=v), flag_values())
    add("batch", "lines", lambda v: b(lines=v),
        [("int", 1, (U,)), ("str", "1", (U,)), ("list str", ["1"], (U,)), ("0", [0], (U,)), ("-1", [-1], (U,)),
         ("2.5", [2.5], (U,)), ("bool", [True], (U,)), ("no such line", [7], (U,)), ("10**30", [10 ** 30], (U,)),
         ("object", object(), (U,))])
    add("batch", "job_timeout", lambda v: b(job_timeout=v), number_values(zero_ok=True))
    add("batch", "job_memory", lambda v: b(job_memory=v),
        number_values(integer=True, zero_ok=True) + [("1 byte", 1, (U,))])
    add("batch", "root", lambda v: morphkit.batch([{"command": "build", "neutral": "neutral.obj",
                                                    "output": "out/x.glb"}], root=v),
        [x for x in path_values(e, "dir") if x[0] != "None"])
    add("batch", "cores", lambda v: b(cores=v), number_values(integer=True, zero_ok=True))
    add("dask.run", "manifest", lambda v: morphkit.dask.run(v, client=None),
        [x for x in path_values(e, "in") if x[0] not in ("None",)])
    add("dask.run", "client", lambda v: morphkit.dask.run(e.manifest, client=v), [("None", None, (U,)), ("int", 1, (U,))])
    return cases


COUNTS = {}


def strings_in(value, depth=0):
    """The paths and names inside a value (a dict's keys and values, a list's items)."""
    if depth > 20:
        return []
    if isinstance(value, (str, os.PathLike)):
        return [os.fspath(value)] if str(value) and "\0" not in str(value) else []
    if isinstance(value, dict):
        return [s for k, v in value.items() for s in strings_in(k, depth + 1) + strings_in(v, depth + 1)]
    if isinstance(value, (list, tuple)):
        return [s for v in value for s in strings_in(v, depth + 1)]
    return []


def names_argument(error, argument, value):
    """Whether the error says which argument (its option, message or file) is at fault: by its name
    (or its singular: "target", "line"), by the path or name given, or "<bytes>" for a file's bytes."""
    text = " ".join([error.option, str(error), error.file])
    words = [argument, argument.replace("_", "-")] + strings_in(value)
    if argument.endswith("s"):
        words.append(argument[:-1])
    if isinstance(value, (bytes, bytearray)):
        words.append("<bytes>")
    return any(w and w in text for w in words)


def test_every_function_refuses_every_wrong_argument(env):
    cases = arguments(env)
    functions = {f for f, *_ in cases}
    failures, checked = [], 0
    for function, argument, call, values in cases:
        for label, value, kinds in values:
            checked += 1
            where = f"{function}({argument}={label})"
            try:
                call(value)
            except morphkit.Error as e:
                if type(e) not in kinds:
                    failures.append(f"{where}: {type(e).__name__} (want {'/'.join(k.__name__ for k in kinds)}): {e}")
                elif not names_argument(e, argument, value):
                    failures.append(f"{where}: the error does not name {argument}: {e} (option {e.option!r})")
            except Exception as e:  # noqa: BLE001 - exactly what must not happen
                failures.append(f"{where}: raw {type(e).__name__}: {e}")
            else:
                failures.append(f"{where}: accepted")
            left = sorted(str(p.relative_to(env.out)) for p in env.out.rglob("*"))
            if left:
                failures.append(f"{where}: left {left} in the output folder")
                for p in sorted(env.out.rglob("*"), reverse=True):
                    p.rmdir() if p.is_dir() else p.unlink()
            changed = [p.name for p, data in env.inputs.items() if not p.is_file() or p.read_bytes() != data]
            if changed:
                failures.append(f"{where}: changed the input(s) {changed}")
                for p in changed:
                    (env.root / p).write_bytes(env.inputs[env.root / p])
    COUNTS.update(functions=len(functions), arguments=len({(f, a) for f, a, *_ in cases}), values=checked)
    print(f"\n{len(functions)} functions, {COUNTS['arguments']} arguments, {checked} wrong values")
    assert not failures, f"{len(failures)} of {checked}:\n" + "\n".join(failures)


def test_the_baselines_succeed(env):
    """The calls the cases start from work with good values, so a refusal above is the wrong value's."""
    out = env.root / "baseline"
    out.mkdir()
    assert morphkit.build(env.neutral, {"up": env.up}, out / "a.glb", report=out / "a.json")["ok"]
    assert morphkit.build(env.arrays, {"up": QUAD}, out / "b.glb")["ok"]
    assert morphkit.build_rig(env.rig, out / "c.glb", threads=1)["ok"]
    assert morphkit.inspect(env.glb)["meshes"][0]["targets"][0]["name"] == "up"
    assert list(morphkit.sample(env.glb, fps=10)) == ["up"]
    assert morphkit.extract(env.glb, out / "x", mesh=0, scale=2)["targets"] == ["up"]
    assert morphkit.animate(env.glb, out / "d.glb", frames=3, replace_clips=True)["added"]
    assert morphkit.targets(env.glb, out / "e.glb", rename_maps=[env.map])["after"] == ["raised"]
    assert morphkit.targets(env.glb, out / "f.glb", add={"second": env.up}, reorder=["second", "up"])["after"] == \
        ["second", "up"]
    [line] = morphkit.batch(env.manifest, jobs=1, cores=1, job_timeout=60, job_memory=1 << 30, lines=[1])
    assert line["status"] == "ok", line


def test_a_limit_is_taken_only_by_the_commands_it_bounds(env):
    """Each limit row names its commands (the "commands" of morphkit._morphkit.option_table()); another command refuses
    the keyword as unknown instead of ignoring it, as its CLI --help lacks the flag."""
    out = env.root / "limits"
    out.mkdir()
    calls = {"build": lambda **kw: morphkit.build(env.neutral, {"up": env.up}, out / "a.glb", **kw),
             "inspect": lambda **kw: morphkit.inspect(env.glb, **kw),
             "sample": lambda **kw: morphkit.sample(env.glb, **kw),
             "validate": lambda **kw: morphkit.validate(env.glb, **kw),
             "extract": lambda **kw: morphkit.extract(env.glb, out / "x", **kw),
             "targets": lambda **kw: morphkit.targets(env.glb, out / "t.glb", rename={"up": "raised"}, **kw)}
    refused = 0
    for row in rows(lambda r: r["limit"]):
        for command, call in calls.items():
            if command in row["commands"]:
                continue
            with pytest.raises(morphkit.UsageError) as e:
                call(**{row["name"]: row["default"]})
            assert e.value.option == row["name"] and "unknown option" in str(e.value), (command, row["name"])
            refused += 1
    assert refused >= 20  # maxValidateBytes alone is refused by five of them


DEEP = """
import morphkit, sys
try:
    morphkit.inspect(sys.argv[1], **eval(sys.argv[2]))
except morphkit.Error as e:
    print(type(e).__name__, e.option, str(e))
"""


@pytest.mark.parametrize("limits,kind,words", [
    ({"max_json_depth": 10 ** 6}, "UsageError", "max_json_depth must be 1..10000"),
    ({"max_json_depth": 10 ** 30}, "UsageError", "max_json_depth must be 1..10000"),
    ({"max_json_depth": 10000}, "InputError", "deep"),
    ({}, "InputError", "deep")])
def test_a_300000_deep_json_is_refused_without_a_crash(tmp_path, limits, kind, words):
    """The CLI caps --max-json-depth at 10,000; Python takes the same row, so a 300,000-deep file
    can never reach the parser's recursion (it segfaulted the interpreter)."""
    deep = tmp_path / "deep.gltf"
    deep.write_text('{"asset": {"version": "2.0"}, "extras": ' + "[" * 300000 + "]" * 300000 + "}")
    r = subprocess.run([sys.executable, "-c", DEEP, str(deep), repr(limits)], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, f"exit {r.returncode}: {r.stderr[-2000:]}"
    assert r.stdout.startswith(kind) and words in r.stdout, r.stdout
