"""The Python module against the CLI: the same bytes for the same input, inspect and sample equal
to the CLI's JSON, each error kind raising its exception (run by ctest as `python`)."""

import json
import os
import pathlib
import pydoc
import re
import subprocess
import sys
import warnings

import numpy as np
import pytest

import morphkit

ROOT = pathlib.Path(__file__).resolve().parents[2]
HEAD = ROOT / "samples" / "head"
BIN = os.environ.get("MORPHKIT_BIN", str(ROOT / "build" / "morphkit"))


def cli(*args, check=True):
    r = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True)
    if check:
        assert r.returncode == 0, f"morphkit {' '.join(map(str, args))}:\n{r.stderr}"
    return r


def assert_valid(*files):
    """The Khronos validator: 0 errors, 0 warnings (tools/js/validate.mjs)."""
    r = subprocess.run(["node", str(ROOT / "tools/js/validate.mjs"), *map(str, files)], capture_output=True, text=True)
    assert r.returncode == 0, f"glTF-Validator:\n{r.stdout}{r.stderr}"


HEAD_TARGETS = {"happiness": HEAD / "happiness.obj", "surprised": HEAD / "surprise.obj"}
EKMAN = sorted(p.stem for p in HEAD.glob("*.obj") if p.stem != "neutral")  # --targets-dir's order


def test_build_from_files_is_the_cli_build(tmp_path):
    (tmp_path / "cli").mkdir(), (tmp_path / "py").mkdir()
    out = cli("build", HEAD / "neutral.obj", "--target", f"happiness={HEAD / 'happiness.obj'}", "--target",
              f"surprised={HEAD / 'surprise.obj'}", "--quantize", "--frames", 12, "--interpolation", "hermite",
              "-o", tmp_path / "cli" / "head.glb").stdout
    report = morphkit.build(HEAD / "neutral.obj", HEAD_TARGETS, tmp_path / "py" / "head.glb", quantize=True,
                            frames=12, interpolation="hermite")
    assert (tmp_path / "py" / "head.glb").read_bytes() == (tmp_path / "cli" / "head.glb").read_bytes()
    assert_valid(tmp_path / "py" / "head.glb")
    wrote = re.search(r"(\d+) vertices, (\d+) triangles, (\d+) primitives, (\d+) targets, (\d+) clips, (\d+) bytes", out)
    assert [report["counts"][k] for k in ("vertices", "triangles", "primitives", "targets", "clips")] + \
        [report["bytes"]["output"]] == [int(g) for g in wrote.groups()]
    # The report is the one `morphkit build --report` writes: the same writer, the same keys.
    cli("build", HEAD / "neutral.obj", "--target", f"happiness={HEAD / 'happiness.obj'}", "--target",
        f"surprised={HEAD / 'surprise.obj'}", "--quantize", "--frames", 12, "--interpolation", "hermite",
        "--report", tmp_path / "cli" / "report.json", "-o", tmp_path / "cli" / "head2.glb")
    written = json.loads((tmp_path / "cli" / "report.json").read_text())
    assert set(written) == set(report) - {"glb"}
    assert written["options"] == report["options"] and report["ok"] is True and report["exitCode"] == 0
    assert report["options"]["quantize"] is True and report["options"]["frames"] == 12
    assert report["files"] == [str(tmp_path / "py" / "head.glb")] and report["glb"] is None
    step = float(re.search(r"quantization: step (\S+),", out).group(1))
    assert report["quantization"]["step"] == pytest.approx(step, rel=1e-2)
    assert report["quantization"]["maxMorphedError"] <= report["quantization"]["step"]
    assert set(report["bytes"]["byCategory"]) >= {"geometry", "targets", "animation"}


def test_build_without_output_returns_the_glb_bytes(tmp_path):
    cli("build", HEAD / "neutral.obj", "--target", HEAD / "happiness.obj", "-o", tmp_path / "head.glb")
    report = morphkit.build(str(HEAD / "neutral.obj"), [("happiness", str(HEAD / "happiness.obj"))], name="head")
    assert report["files"] == []
    assert report["glb"] == (tmp_path / "head.glb").read_bytes()
    assert report["bytes"]["output"] == len(report["glb"])
    # inspect and sample take the bytes too.
    assert morphkit.inspect(report["glb"])["meshes"][0]["targets"][0]["name"] == "happiness"
    assert morphkit.inspect(report["glb"])["fileBytes"] == len(report["glb"])


def grid(n=6):
    """A wavy n x n grid of quads in two materials, with texcoords: positions (n*n, 3), faces (F, 4)."""
    u, v = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    positions = np.stack([u.ravel(), v.ravel(), 0.1 * np.sin(3 * u.ravel())], axis=1).astype(np.float32)
    texcoords = np.stack([u.ravel(), v.ravel()], axis=1).astype(np.float32)
    faces = np.array([[r * n + c, r * n + c + 1, (r + 1) * n + c + 1, (r + 1) * n + c]
                      for r in range(n - 1) for c in range(n - 1)], dtype=np.uint32)
    face_materials = np.array([0 if f % (n - 1) < (n - 1) // 2 else 1 for f in range(len(faces))], dtype=np.int32)
    return positions, texcoords, faces, face_materials


COLORS = [np.float32([0.8, 0.25, 0.2]), np.float32([0.3, 0.6, 0.9])]


def write_obj(path, positions, texcoords=None, faces=None, face_materials=None, mtl=None):
    lines = [f"mtllib {mtl}"] if mtl else []
    lines += ["v %.9g %.9g %.9g" % tuple(p) for p in positions]
    if texcoords is not None:
        lines += ["vt %.9g %.9g" % tuple(t) for t in texcoords]
    current = None
    for f, face in enumerate(faces):
        if face_materials is not None and face_materials[f] != current:
            current = face_materials[f]
            lines.append(f"usemtl m{current}")
        corner = "{0}/{0}" if texcoords is not None else "{0}"
        lines.append("f " + " ".join(corner.format(i + 1) for i in face))
    path.write_text("\n".join(lines) + "\n")


def test_build_from_numpy_is_the_cli_build_of_the_same_obj(tmp_path):
    positions, texcoords, faces, face_materials = grid()
    lift = positions.copy()
    lift[:, 2] += 0.2 * positions[:, 0] * positions[:, 1]
    moved = np.array([3, 7, 8, 20], dtype=np.uint32)
    deltas = np.float32([[0, 0, 0.05], [0.01, 0, 0], [0, -0.02, 0.03], [0.04, 0.04, 0]])
    poke = positions.copy()  # what the sparse deltas make of the neutral: added in double, rounded once
    poke[moved] = (positions[moved].astype(np.float64) + deltas.astype(np.float64)).astype(np.float32)

    (tmp_path / "in").mkdir(), (tmp_path / "cli").mkdir(), (tmp_path / "py").mkdir()
    (tmp_path / "in" / "grid.mtl").write_text("".join(
        f"newmtl m{i}\nKd %.9g %.9g %.9g\n" % tuple(c) for i, c in enumerate(COLORS)))
    write_obj(tmp_path / "in" / "neutral.obj", positions, texcoords, faces, face_materials, mtl="grid.mtl")
    write_obj(tmp_path / "in" / "lift.obj", lift, texcoords, faces, face_materials)
    write_obj(tmp_path / "in" / "poke.obj", poke, texcoords, faces, face_materials)
    cli("build", tmp_path / "in" / "neutral.obj", "--target", tmp_path / "in" / "lift.obj", "--target",
        tmp_path / "in" / "poke.obj", "--frames", 10, "--quantize", "-o", tmp_path / "cli" / "grid.glb")

    neutral = {"positions": positions, "texcoords": texcoords, "faces": faces, "face_materials": face_materials,
               "materials": [{"name": f"m{i}", "color": list(c)} for i, c in enumerate(COLORS)]}
    report = morphkit.build(neutral, {"lift": lift, "poke": {"indices": moved, "deltas": deltas}},
                            output=tmp_path / "py" / "grid.glb", frames=10, quantize=True)
    assert (tmp_path / "py" / "grid.glb").read_bytes() == (tmp_path / "cli" / "grid.glb").read_bytes()
    assert_valid(tmp_path / "py" / "grid.glb")
    assert report["counts"]["targets"] == 2 and report["counts"]["primitives"] == 2 and report["counts"]["clips"] == 2
    # Lists of floats and ints work as well as arrays.
    again = morphkit.build({**neutral, "positions": positions.tolist(), "faces": faces.tolist()},
                           [("lift", lift.tolist()), ("poke", {"indices": moved.tolist(), "deltas": deltas.tolist()})],
                           name="grid", frames=10, quantize=True)
    assert again["glb"] == (tmp_path / "cli" / "grid.glb").read_bytes()


def test_mixed_polygons_with_face_sizes(tmp_path):
    positions = np.float32([[0, 0, 0], [1, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0], [0, 1, 0], [1, 2, 0]])
    neutral = {"positions": positions, "face_sizes": [4, 4, 3], "indices": [0, 1, 4, 5, 1, 2, 3, 4, 5, 4, 6]}
    up = positions + np.float32([0, 0, 0.5]) * (positions[:, 1:2] > 1.5)
    report = morphkit.build(neutral, {"up": up}, tmp_path / "poly.glb")
    assert report["counts"]["triangles"] == 5
    assert_valid(tmp_path / "poly.glb")


def test_inspect_is_the_cli_json(tmp_path):
    out = tmp_path / "head.glb"
    morphkit.build(HEAD / "neutral.obj", {n: HEAD / f"{n}.obj" for n in EKMAN}, out, quantize=True,
                   timeline=ROOT / "samples/timelines/tour-hermite.json")
    expected = json.loads(cli("inspect", out, "--json").stdout)
    assert morphkit.inspect(out) == expected
    assert [t["name"] for t in morphkit.inspect(str(out))["meshes"][0]["targets"]] == EKMAN


def test_sample_is_the_cli_sample(tmp_path):
    out = tmp_path / "seed.glb"
    morphkit.build(HEAD / "neutral.obj", HEAD_TARGETS, out, frames=12, interpolation="hermite")
    for clip, fps in (("happiness", None), ("surprised", 30)):
        args = ["sample", out, "--clip", clip, "--format", "json"] + (["--fps", fps] if fps else [])
        expected = json.loads(cli(*args).stdout)["clips"][0]
        ((name, (times, names, weights)),) = morphkit.sample(out, clip, fps).items()
        assert name == clip
        assert names == expected["targets"] == ["happiness", "surprised"]
        assert times.tolist() == expected["times"]
        assert weights.shape == (len(expected["times"]), 2)
        assert weights.tolist() == expected["weights"]
    every = morphkit.sample(out)  # every clip, as the CLI samples them
    assert list(every) == [c["name"] for c in json.loads(cli("sample", out, "--format", "json").stdout)["clips"]]
    times, names, weights = every["happiness"]
    assert weights[-1].tolist() == [1.0, 0.0]
    assert morphkit.sample(out.read_bytes(), "happiness")["happiness"][2].tolist() == weights.tolist()


def error_of(call):
    with pytest.raises(morphkit.Error) as info:
        call()
    return info.value


def test_usage_errors(tmp_path):
    neutral = str(HEAD / "neutral.obj")
    e = error_of(lambda: morphkit.build(neutral, [("a", HEAD / "happiness.obj"), ("a", HEAD / "surprise.obj")],
                                        tmp_path / "x.glb"))
    assert type(e) is morphkit.UsageError and "duplicate target name 'a'" in e.message and e.hint
    assert e.file == str(HEAD / "surprise.obj")
    e = error_of(lambda: morphkit.build(neutral, HEAD_TARGETS, tmp_path / "x.glb", scale=-1))
    assert type(e) is morphkit.UsageError and e.message.startswith("scale ") and e.option == "scale"
    assert "scale 0.01" in e.hint
    assert type(error_of(lambda: morphkit.build(neutral, HEAD_TARGETS, tmp_path / "x.obj"))) is morphkit.UsageError
    assert type(error_of(lambda: morphkit.build(neutral, HEAD_TARGETS, compress="zip"))) is morphkit.UsageError
    assert type(error_of(lambda: morphkit.build(neutral, HEAD_TARGETS, colour=1))) is morphkit.UsageError
    e = error_of(lambda: morphkit.build(neutral, HEAD_TARGETS, bake=30))
    assert type(e) is morphkit.UsageError and "bake needs clips" in e.message
    assert not (tmp_path / "x.glb").exists()


def test_input_errors_name_the_file_and_line(tmp_path):
    e = error_of(lambda: morphkit.build(tmp_path / "missing.obj", {}, tmp_path / "x.glb"))
    assert type(e) is morphkit.InputError and e.file == str(tmp_path / "missing.obj")
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1,5 0\nf 1 2 3\n")
    e = error_of(lambda: morphkit.build(bad, {}, tmp_path / "x.glb"))
    assert type(e) is morphkit.InputError and (e.file, e.line) == (str(bad), 3)
    assert str(e).startswith(f"{bad}:3: ")
    other = tmp_path / "other.obj"
    other.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    e = error_of(lambda: morphkit.build(HEAD / "neutral.obj", {"other": other}, tmp_path / "x.glb"))
    assert type(e) is morphkit.InputError and e.file == str(other) and "has 3 vertices" in e.message and e.hint
    e = error_of(lambda: morphkit.inspect(bad))
    assert type(e) is morphkit.InputError and e.file == str(bad)
    e = error_of(lambda: morphkit.sample(tmp_path / "missing.glb"))
    assert type(e) is morphkit.InputError


def test_output_error(tmp_path):
    e = error_of(lambda: morphkit.build(HEAD / "neutral.obj", HEAD_TARGETS, tmp_path / "no" / "such" / "x.glb"))
    assert type(e) is morphkit.OutputError and e.hint == "create it first"


TRIANGLE = {"positions": np.float32([[0, 0, 0], [1, 0, 0], [0, 1, 0]]), "faces": np.array([[0, 1, 2]])}


@pytest.mark.parametrize("neutral, targets, words", [
    ({**TRIANGLE, "positions": np.zeros((3, 2))}, {}, "shape (N, 3)"),
    ({**TRIANGLE, "positions": np.zeros(9)}, {}, "shape (N, 3)"),
    ({**TRIANGLE, "faces": np.array([[0, 1]])}, {}, "K >= 3"),
    ({**TRIANGLE, "faces": np.array([[0, 1, 3]])}, {}, "names position 4 of 3"),
    ({**TRIANGLE, "faces": np.array([[0, 1, -1]])}, {}, "outside"),
    ({**TRIANGLE, "positions": np.float32([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]])}, {}, "not a finite number"),
    ({**TRIANGLE, "texcoords": np.zeros((2, 2))}, {}, "texcoords has 2 elements"),
    ({**TRIANGLE, "face_materials": [0]}, {}, "names material 0 of 0"),
    ({"positions": TRIANGLE["positions"], "face_sizes": [3], "indices": [0, 1]}, {}, "3 corners but there are 2"),
    (TRIANGLE, {"t": np.zeros((2, 3))}, "6 position numbers; the neutral 3 positions"),
    (TRIANGLE, {"t": np.zeros((3, 3, 1))}, "shape (N, 3)"),
    (TRIANGLE, {"t": {"indices": [0, 5], "deltas": np.zeros((2, 3))}}, "names position 6 of 3"),
    (TRIANGLE, {"t": {"indices": [0, 1], "deltas": np.zeros((1, 3))}}, "2 sparse indices but 3 delta numbers"),
    (TRIANGLE, {"t": {"indices": [1, 1], "deltas": np.zeros((2, 3))}}, "listed twice"),
    (TRIANGLE, {"t": ["a", "b", "c"]}, "must hold numbers"),
])
def test_wrong_arrays_raise_input_errors(tmp_path, neutral, targets, words):
    e = error_of(lambda: morphkit.build(neutral, targets, tmp_path / "x.glb"))
    assert type(e) is morphkit.InputError and words in e.message, e.message
    assert not (tmp_path / "x.glb").exists()


def test_array_errors_name_the_element():
    e = error_of(lambda: morphkit.build({"positions": TRIANGLE["positions"], "face_sizes": [3, 2],
                                         "indices": [0, 1, 2, 0, 1]}, {}))
    assert (e.file, e.line) == ("<neutral>", 2) and "face 2 has 2 corners" in e.message
    e = error_of(lambda: morphkit.build(TRIANGLE, {"t": {"indices": [0, 7], "deltas": np.zeros((2, 3))}}))
    assert (e.file, e.line) == ("<target t>", 2)


def test_warnings_go_to_python_warnings():
    normals = np.float32([[0, 0, 1]] * 3)
    with pytest.warns(morphkit.MorphkitWarning, match="target has no normals of its own") as caught:
        report = morphkit.build({**TRIANGLE, "normals": normals}, {"t": TRIANGLE["positions"] * 2})
    assert report["warnings"] and report["warnings"][0]["file"] == "<target t>"
    assert str(caught[0].message).startswith("<target t>: ")


def test_timeline_and_bake_are_the_cli_options(tmp_path):
    timeline = ROOT / "samples/timelines/tour-hermite.json"
    (tmp_path / "cli").mkdir(), (tmp_path / "py").mkdir()
    cli("build", HEAD / "neutral.obj", "--targets-dir", HEAD, "--timeline", timeline, "--bake", 30,
        "-o", tmp_path / "cli" / "tour.glb")
    morphkit.build(HEAD / "neutral.obj", {n: HEAD / f"{n}.obj" for n in EKMAN}, tmp_path / "py" / "tour.glb",
                   timeline=timeline, bake=30)
    assert (tmp_path / "cli" / "tour.glb").read_bytes() == (tmp_path / "py" / "tour.glb").read_bytes()


def test_help_shows_the_docstrings():
    text = pydoc.render_doc(morphkit, renderer=pydoc.plaintext)
    for words in ("build(neutral, targets=()", "inspect(source", "sample(source, clip=None, fps=None",
                  "class InputError", "numpy arrays"):
        assert words in text, words
    assert "face_sizes" in morphkit.build.__doc__ and "weights" in morphkit.sample.__doc__


def test_readme_python_example_runs(tmp_path):
    readme = (ROOT / "README.md").read_text()
    code = re.search(r"<!-- example: readme_example.py -->\n```python\n(.*?)```", readme, re.S).group(1)
    (tmp_path / "samples").symlink_to(ROOT / "samples")
    package = str(pathlib.Path(morphkit.__file__).resolve().parents[1])  # the folder holding morphkit/
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": package, "PYTHONWARNINGS": "error"})
    assert r.returncode == 0, r.stderr
    assert "raise" in r.stdout and "(25, 1)" in r.stdout
    assert "14 targets; ['inbetween', 'corrective', 'split', 'split', 'mirror']" in r.stdout, r.stdout
    assert_valid(tmp_path / "square.glb", tmp_path / "head-rig.glb")


def test_timeline_as_a_dict_is_the_timeline_file(tmp_path):
    timeline = ROOT / "samples/timelines/tour-hermite.json"
    targets = {n: HEAD / f"{n}.obj" for n in EKMAN}
    from_file = morphkit.build(HEAD / "neutral.obj", targets, name="tour", timeline=timeline)
    from_dict = morphkit.build(HEAD / "neutral.obj", targets, name="tour", timeline=json.loads(timeline.read_text()))
    assert from_dict["glb"] == from_file["glb"] and from_dict["counts"]["clips"] == 1
    bad = json.loads(timeline.read_text())
    bad["clips"][0]["sequence"][0]["to"] = "nobody"
    e = error_of(lambda: morphkit.build(HEAD / "neutral.obj", targets, timeline=bad))
    assert type(e) is morphkit.InputError and e.file == "<timeline>" and "unknown target 'nobody'" in e.message


def test_normals_from_arrays_are_the_obj_normals(tmp_path):
    positions, _, faces, _ = grid(5)
    normals = np.tile(np.float32([0, 0, 1]), (len(positions), 1))
    bent = positions.copy()
    bent[:, 2] += 0.3 * positions[:, 0] ** 2
    bent_normals = np.stack([-0.6 * positions[:, 0], np.zeros(len(positions)), np.ones(len(positions))],
                            axis=1).astype(np.float32)

    def obj(path, p, n):
        lines = ["v %.9g %.9g %.9g" % tuple(v) for v in p] + ["vn %.9g %.9g %.9g" % tuple(v) for v in n]
        lines += ["f " + " ".join(f"{i + 1}//{i + 1}" for i in face) for face in faces]
        path.write_text("\n".join(lines) + "\n")

    (tmp_path / "cli").mkdir()
    obj(tmp_path / "neutral.obj", positions, normals)
    obj(tmp_path / "bend.obj", bent, bent_normals)
    cli("build", tmp_path / "neutral.obj", "--target", tmp_path / "bend.obj", "-o", tmp_path / "cli" / "n.glb")
    report = morphkit.build({"positions": positions, "normals": normals, "faces": faces},
                            {"bend": {"positions": bent, "normals": bent_normals}}, name="n")
    assert report["glb"] == (tmp_path / "cli" / "n.glb").read_bytes()
    assert report["warnings"] == []


def test_capture_takes_are_the_cli_options(tmp_path):
    r = subprocess.run(["node", str(ROOT / "tools/bench/make_take.mjs"), str(tmp_path), "--seconds", "3"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rig = tmp_path / "rig"
    names = sorted(p.stem for p in rig.glob("*.obj") if p.stem != "neutral")
    (tmp_path / "cli").mkdir(), (tmp_path / "py").mkdir()
    out = cli("build", rig / "neutral.obj", "--targets-dir", rig, "--capture", tmp_path / "take.csv", "--fit",
              "linear", "--fit-tolerance", 0.002, "-o", tmp_path / "cli" / "face.glb").stdout
    with pytest.warns(morphkit.MorphkitWarning, match="head and eye rotation columns ignored"):
        report = morphkit.build(rig / "neutral.obj", {n: rig / f"{n}.obj" for n in names}, tmp_path / "py" / "face.glb",
                                captures=[tmp_path / "take.csv"], fit="linear", fit_tolerance=0.002)
    assert (tmp_path / "py" / "face.glb").read_bytes() == (tmp_path / "cli" / "face.glb").read_bytes()
    assert_valid(tmp_path / "py" / "face.glb")
    (capture,) = report["captures"]
    keys = int(re.search(r"rows -> (\d+) keys", out).group(1))
    assert capture["clip"] == "take" and capture["keys"] == keys and capture["maxError"] <= 0.002


HAVE_BLENDER = subprocess.run(["sh", "-c", "command -v blender"], capture_output=True).returncode == 0


@pytest.mark.skipif(not HAVE_BLENDER, reason="blender is not installed (tools/setup.sh installs it)")
def test_blender_shape_keys_through_the_in_memory_api(tmp_path):
    out = tmp_path / "cube.glb"
    package = str(pathlib.Path(morphkit.__file__).resolve().parents[1])
    r = subprocess.run(["blender", "-b", "--factory-startup", "--python", str(ROOT / "tools/blender/export_shape_keys.py"),
                        "--", str(out), "--demo", "--frames", "12"], capture_output=True, text=True, timeout=300,
                       env={**os.environ, "PYTHONPATH": package})
    line = next((l for l in r.stdout.splitlines() if l.startswith("MORPHKIT_RESULT ")), None)
    assert line, r.stdout + r.stderr
    result = json.loads(line[len("MORPHKIT_RESULT "):])
    assert result["names"] == ["bulge", "twist"] and result["clips"] == 2
    assert_valid(out)
    info = morphkit.inspect(out)
    assert [t["name"] for t in info["meshes"][0]["targets"]] == ["bulge", "twist"]
    # bulge scales the top face's x and y by 1.2: its corners (1, 1) move by 0.2 * sqrt(2).
    assert info["meshes"][0]["targets"][0]["maxDisplacement"] == pytest.approx(0.2 * 2 ** 0.5, rel=1e-6)
    assert "TEXCOORD_0" in info["meshes"][0]["primitives"][0]["attributes"]


def test_build_rig_is_the_cli_build_of_the_rig_file(tmp_path):
    """morphkit.build_rig(RIG) writes the bytes `morphkit build --rig RIG` writes, reports the rig's
    derived targets, and refuses options the rig file holds, and a broken rig file, as the CLI does."""
    rig = ROOT / "samples" / "rigs" / "head.rig.json"
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    cli_glb, py_glb = tmp_path / "cli" / "head-rig.glb", tmp_path / "py" / "head-rig.glb"
    cli("build", "--rig", rig, "-o", cli_glb)
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        report = morphkit.build_rig(rig, py_glb, threads=2)
        in_memory = morphkit.build_rig(rig, name="head-rig")
    assert py_glb.read_bytes() == cli_glb.read_bytes()
    assert in_memory["glb"] == cli_glb.read_bytes()
    assert_valid(py_glb)
    names = [t["name"] for t in morphkit.inspect(py_glb)["meshes"][0]["targets"]]
    assert report["counts"]["targets"] == len(names)
    # In the order the CLI prints its "rig:" lines (the operations on clips first).
    assert [(op["op"], op["fitted"]) for op in report["rig"]] == [
        ("inbetween", False), ("corrective", True), ("split", False), ("split", False), ("mirror", False)]
    assert 0 < report["rig"][1]["maxError"] <= 1e-4
    assert {"happiness@0.5", "browRaise_L", "browRaise_R", "lipCornerPull_L_mirrored"} <= set(names)
    with pytest.raises(morphkit.UsageError, match="quantize is not taken with a rig file: the rig file holds it"):
        morphkit.build_rig(rig, quantize=True)
    bad = tmp_path / "bad.rig.json"
    bad.write_text(json.dumps({"neutral": str(HEAD / "neutral.obj"), "targets": [str(HEAD / "happiness.obj")],
                               "operations": [{"split": {"from": "nobody", "into": ["a", "b"]}}]}))
    r = cli("build", "--rig", bad, "-o", tmp_path / "bad-cli.glb", check=False)
    assert r.returncode == 3, r.stderr
    with pytest.raises(morphkit.InputError) as e:
        morphkit.build_rig(bad, tmp_path / "bad.glb")
    assert "/operations/0" in str(e.value), str(e.value)
    assert not (tmp_path / "bad.glb").exists()


def test_new_user_mistakes_give_clear_typed_errors(tmp_path):
    """The mistakes a new user makes (issue 23) each raise a morphkit error naming the keyword."""
    neutral = HEAD / "neutral.obj"
    e = error_of(lambda: morphkit.build(neutral, HEAD_TARGETS, capture="take.csv"))
    assert type(e) is morphkit.UsageError and e.option == "capture" and "captures" in e.hint
    e = error_of(lambda: morphkit.build(neutral, HEAD_TARGETS, quantise=True))
    assert type(e) is morphkit.UsageError and "quantize" in e.hint
    for kwargs, words in (({"threads": -1}, "threads must be 0..1024, not -1"),
                          ({"frames": 2.5}, "frames must be a whole number, not 2.5"),
                          ({"quantize": "yes"}, "quantize must be True or False, not str 'yes'"),
                          ({"position_error": 0, "quantize": True}, "position_error must be a positive number"),
                          ({"position_error": float("nan"), "quantize": True}, "position_error must be"),
                          ({"position_error": -1, "quantize": True}, "position_error must be"),
                          ({"max_json_depth": 10 ** 6}, "max_json_depth must be 1..10000"),
                          ({"compress": "zip"}, "compress must be none, meshopt or draco, not 'zip'"),
                          ({"timeline": "t.json", "frames": 3}, "frames cannot be given with timeline"),
                          ({"fit": "linear"}, "fit applies with captures only")):
        e = error_of(lambda: morphkit.build(neutral, HEAD_TARGETS, tmp_path / "x.glb", **kwargs))
        assert type(e) is morphkit.UsageError and words in e.message, (kwargs, e.message)
        assert e.option, kwargs
    e = error_of(lambda: morphkit.build(str(neutral) + "\0x", HEAD_TARGETS, tmp_path / "x.glb"))
    assert type(e) is morphkit.UsageError and "NUL" in e.message
    # A list of paths, as --target PATH: each named after its file stem.
    report = morphkit.build(neutral, [HEAD / "happiness.obj", HEAD / "surprise.obj"], tmp_path / "l.glb")
    assert [t["name"] for t in morphkit.inspect(tmp_path / "l.glb")["meshes"][0]["targets"]] == ["happiness", "surprise"]
    assert report["counts"]["targets"] == 2
    e = error_of(lambda: morphkit.build(neutral, [("a", "b", "c")]))
    assert type(e) is morphkit.UsageError and e.option == "targets"
    e = error_of(lambda: morphkit.inspect(12))
    assert type(e) is morphkit.UsageError
    assert not (tmp_path / "x.glb").exists()


def test_targets_dir_target_engine_and_report_are_the_cli_options(tmp_path):
    (tmp_path / "cli").mkdir(), (tmp_path / "py").mkdir()
    cli("build", HEAD / "neutral.obj", "--targets-dir", HEAD, "--frames", 8, "--interpolation", "hermite",
        "--target-engine", "blender", "--report", tmp_path / "cli" / "r.json", "-o", tmp_path / "cli" / "h.glb")
    morphkit.build(HEAD / "neutral.obj", targets_dir=HEAD, frames=8, interpolation="hermite", target_engine="blender",
                   report=tmp_path / "py" / "r.json", output=tmp_path / "py" / "h.glb")
    assert (tmp_path / "py" / "h.glb").read_bytes() == (tmp_path / "cli" / "h.glb").read_bytes()
    a = json.loads((tmp_path / "cli" / "r.json").read_text())
    b = json.loads((tmp_path / "py" / "r.json").read_text())
    assert a["options"] == b["options"] and a["options"]["bake"] == 60  # the preset's bake, echoed
    assert_valid(tmp_path / "py" / "h.glb")
    # A failed build writes its report too, with the exit code the CLI would give.
    with pytest.raises(morphkit.InputError):
        morphkit.build(tmp_path / "missing.obj", {}, tmp_path / "py" / "m.glb", report=tmp_path / "py" / "m.json")
    m = json.loads((tmp_path / "py" / "m.json").read_text())
    assert m["ok"] is False and m["exitCode"] == 3 and m["error"]["file"] == str(tmp_path / "missing.obj")


def test_exclude_and_materials_are_the_cli_options(tmp_path):
    """exclude= is --exclude for targets_dir; materials= is the table's --materials."""
    (tmp_path / "cli").mkdir(), (tmp_path / "py").mkdir()
    mats = tmp_path / "m.json"
    mats.write_text(json.dumps({"materials": {"eyes": {"alpha": 0.5, "doubleSided": True}}}))
    cli("build", HEAD / "neutral.obj", "--targets-dir", HEAD, "--exclude", "s*", "--materials", mats,
        "-o", tmp_path / "cli" / "h.glb")
    report = morphkit.build(HEAD / "neutral.obj", targets_dir=HEAD, exclude=["s*"], materials=mats,
                            output=tmp_path / "py" / "h.glb")
    assert (tmp_path / "py" / "h.glb").read_bytes() == (tmp_path / "cli" / "h.glb").read_bytes()
    assert report["counts"]["targets"] == 4  # sadness and surprise left out
    e = error_of(lambda: morphkit.build(HEAD / "neutral.obj", targets_dir=HEAD, exclude=["*"], output=tmp_path / "x.glb"))
    assert type(e) is morphkit.InputError and "leaves no target" in str(e)
    e = error_of(lambda: morphkit.build(HEAD / "neutral.obj", exclude=["*"], output=tmp_path / "x.glb"))
    assert type(e) is morphkit.UsageError and e.option == "exclude"
    assert not (tmp_path / "x.glb").exists()


def test_extract_animate_targets_are_the_cli_commands(tmp_path):
    """Each editing command gives the CLI's bytes, writes to a path or returns the bytes."""
    src = tmp_path / "src.glb"
    morphkit.build(HEAD / "neutral.obj", HEAD_TARGETS, src, frames=6)
    (tmp_path / "cli").mkdir(), (tmp_path / "py").mkdir()
    cli("extract", src, "-o", tmp_path / "cli" / "x")
    r = morphkit.extract(src, tmp_path / "py" / "x")
    assert r["targets"] == ["happiness", "surprised"]
    for rel in ("neutral.obj", "happiness.obj", "clips.json"):
        assert (tmp_path / "py" / "x" / rel).read_bytes() == (tmp_path / "cli" / "x" / rel).read_bytes(), rel
    assert morphkit.extract(src.read_bytes())["files"].keys() >= {"neutral.obj", "happiness.obj"}

    timeline = ROOT / "samples" / "timelines" / "tour-hermite.json"
    full = tmp_path / "full.glb"
    morphkit.build(HEAD / "neutral.obj", {n: HEAD / f"{n}.obj" for n in EKMAN}, full)
    cli("animate", full, "--timeline", timeline, "-o", tmp_path / "cli" / "a.glb")
    a = morphkit.animate(full, tmp_path / "py" / "a.glb", timeline=timeline)
    assert (tmp_path / "py" / "a.glb").read_bytes() == (tmp_path / "cli" / "a.glb").read_bytes()
    assert a["added"] and a["glb"] is None
    in_memory = morphkit.animate(full, timeline=timeline)
    assert in_memory["glb"] == (tmp_path / "cli" / "a.glb").read_bytes()
    assert_valid(tmp_path / "py" / "a.glb")
    e = error_of(lambda: morphkit.animate(full, tmp_path / "py" / "b.glb"))
    assert type(e) is morphkit.UsageError and "no clips to add" in e.message and "timeline" in e.hint
    e = error_of(lambda: morphkit.animate(full, tmp_path / "py" / "b.glb", timeline=timeline, quantize=True))
    assert type(e) is morphkit.UsageError and e.option == "quantize"

    cli("targets", src, "--rename", "happiness=smile", "--remove", "surprised", "-o", tmp_path / "cli" / "t.glb")
    t = morphkit.targets(src, tmp_path / "py" / "t.glb", rename={"happiness": "smile"}, remove=["surprised"])
    assert (tmp_path / "py" / "t.glb").read_bytes() == (tmp_path / "cli" / "t.glb").read_bytes()
    assert t["after"] == ["smile"]
    assert_valid(tmp_path / "py" / "t.glb")
    e = error_of(lambda: morphkit.targets(src, tmp_path / "py" / "u.glb", rename={"nobody": "x"}))
    assert type(e) is morphkit.UsageError and "nobody" in e.message
    e = error_of(lambda: morphkit.targets(src, tmp_path / "py" / "u.glb"))
    assert type(e) is morphkit.UsageError and "no edits given" in e.message
    assert not (tmp_path / "py" / "u.glb").exists() and not (tmp_path / "py" / "b.glb").exists()


def test_validate_is_the_cli_validate(tmp_path):
    out = tmp_path / "seed.glb"
    morphkit.build(HEAD / "neutral.obj", HEAD_TARGETS, out, frames=6)
    report = morphkit.validate(out)
    expected = json.loads(cli("validate", "--json", out).stdout)
    assert report == expected
    assert report["ok"] and report["exitCode"] == 0 and report["files"][0]["errors"] == 0
    # bytes in, several files at once (a list too), and a file with errors does not raise
    bad = tmp_path / "bad.gltf"
    bad.write_text(json.dumps({"asset": {"version": "2.0"}, "nodes": [{"mesh": 3}]}))
    both = morphkit.validate([out.read_bytes(), bad])
    assert [f["ok"] for f in both["files"]] == [True, False]
    assert both["ok"] is False and both["exitCode"] == 3
    assert any(m["where"].startswith("/nodes/0") for m in both["files"][1]["messages"])
    # typed errors: no file, a missing file, node missing
    with pytest.raises(morphkit.UsageError):
        morphkit.validate()
    with pytest.raises(morphkit.InputError, match="nothing.glb"):
        morphkit.validate(tmp_path / "nothing.glb")
    env = dict(os.environ, MORPHKIT_NODE=str(tmp_path / "no-node"))
    code = f"import morphkit\ntry:\n    morphkit.validate({str(out)!r})\nexcept morphkit.ToolError as e:\n    print('ToolError', e)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert r.stdout.startswith("ToolError") and "Node.js" in r.stdout, r.stdout + r.stderr


def test_targets_combine_and_add_visemes_are_the_cli_options(tmp_path):
    src = tmp_path / "src.glb"
    morphkit.build(HEAD / "neutral.obj", HEAD_TARGETS, src)
    out = tmp_path / "py.glb"
    r = morphkit.targets(src, out, combine={"both": {"happiness": 0.5, "surprised": -0.25}})
    assert r["after"] == r["before"] + ["both"]
    cli("targets", src, "--combine", "both=0.5*happiness+-0.25*surprised", "-o", tmp_path / "cli.glb")
    assert out.read_bytes() == (tmp_path / "cli.glb").read_bytes()
    with pytest.raises(morphkit.UsageError, match="combine"):
        morphkit.targets(src, combine={"x": {"happiness": "lots"}})
    with pytest.raises(morphkit.UsageError):
        morphkit.targets(src, combine={"x": {"nothere": 1.0}})
    # no ARKit targets on the Ekman head: every recipe term is dropped, with warnings, not silently
    with pytest.warns(morphkit.MorphkitWarning):
        v = morphkit.targets(src, add_visemes="oculus")
    assert "viseme_aa" in v["after"]
