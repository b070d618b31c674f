"""morphkit: same-topology expression meshes to glTF 2.0 morph targets and weight animation.

The Python face of libmorphkit (docs/library.md). Every call runs the library's own code, so a
build gives the bytes ``morphkit build`` gives for the same input.

- build(neutral, targets, output=None, **options): a glTF file (or its bytes) from OBJ files or
  numpy arrays; returns a report dict.
- inspect(path): what a .glb/.gltf holds, as ``morphkit inspect --json`` prints it.
- sample(path, clip=None, fps=None): (times, names, weights) of one clip, per the glTF spec.

Errors raise subclasses of morphkit.Error (UsageError, InputError, OutputError) carrying
``file``, ``line``, ``message`` and ``hint``. Warnings go to Python's ``warnings`` module as
morphkit.MorphkitWarning.
"""

import difflib as _difflib
import contextlib as _contextlib
import json as _json
import math as _math
import tempfile as _tempfile
import os
import pathlib
import warnings as _warnings

try:
    import numpy as _np
except ImportError as _e:  # the arrays API and sample() need it; say how to get it
    raise ImportError(
        "morphkit needs numpy: on Debian 12 run 'apt install python3-numpy' and use /usr/bin/python3 "
        "(a pyenv or venv python3 first on PATH lacks Debian's packages), or 'pip install numpy' in your "
        "environment") from _e

from . import _morphkit

__version__ = _morphkit.version
__all__ = ["build", "build_rig", "inspect", "sample", "validate", "extract", "animate", "targets", "batch", "Error",
           "UsageError", "InputError", "OutputError", "ToolError", "MorphkitWarning"]


class Error(Exception):
    """A morphkit error: ``file`` (may be empty), ``line`` (0 when not applicable), ``message``
    (what is wrong), ``hint`` (what to do, may be empty) and ``option`` (the keyword at fault, or ""). ``str()`` reads like the CLI's
    ``FILE:LINE: message``."""

    def __init__(self, message, file="", line=0, hint="", option=""):
        self.message, self.file, self.line, self.hint, self.option = message, file, line, hint, option
        where = f"{file}:{line}: " if file and line else (f"{file}: " if file else "")
        super().__init__(where + message + (f" (hint: {hint})" if hint else ""))


class UsageError(Error):
    """The call asked for something inconsistent: a bad option value, a duplicate name (CLI exit code 2)."""


class InputError(Error):
    """An input is missing, unreadable or malformed, a target does not correspond to the neutral, or an
    array has the wrong shape or an index out of range (CLI exit code 3)."""


class OutputError(Error):
    """The output could not be written (CLI exit code 4)."""


class ToolError(Error):
    """A tool the call runs is missing (validate: Node.js or the npm gltf-validator module; CLI exit
    code 6) or ended without a complete answer (exit code 7)."""


class MorphkitWarning(UserWarning):
    """Something morphkit ignored or changed, and why (the CLI's ``morphkit: warning:`` lines)."""


_KINDS = {"usage": UsageError, "input": InputError, "output": OutputError, "missing_tool": ToolError,
          "tool_failed": ToolError}

# The library's option table (morphkit/options.hpp): every keyword of build(), its default, its
# help; the values are checked by the library, not here.
_TABLE = _morphkit.option_table()
_OPTIONS = {row["name"] for row in _TABLE if "build" in row["commands"]}
# Each command's limit keywords: the rows that name it (the CLI's --help shows the same ones).
_LIMITS = {command: {row["name"] for row in _TABLE if row["limit"] and command in row["commands"]}
           for command in ("inspect", "sample", "validate", "extract", "targets")}
_PATHS = {row["name"] for row in _TABLE if row["path"]}
_RIG_OVERRIDES = {row["name"] for row in _TABLE if row["rig_override"]}
_ANIMATE = {row["name"] for row in _TABLE if "animate" in row["commands"]}


def _options_doc(rows):
    """The keyword arguments' lines of a docstring, from the option table."""
    lines = []
    for row in rows:
        default = row["default"]
        shown = "" if default in ("", [], 0.0) and row["type"] != 0 else f" (default {default!r})"
        choices = f" [{', '.join(row['choices'])}]" if row["choices"] else ""
        lines.append(f"    {row['name']}{choices}{shown}: {row['help']}")
    return "\n".join(lines)


def _finish(outcome):
    """(error, value, warnings) from the C++ side -> value, warnings emitted, or the right exception."""
    error, value, warns = outcome
    for file, line, message in warns:
        where = f"{file}:{line}: " if file and line else (f"{file}: " if file else "")
        _warnings.warn(where + message, MorphkitWarning, stacklevel=3)
    if error is not None:
        raise _KINDS[error["kind"]](error["message"], error["file"], error["line"], error["hint"], error["option"])
    return value


def _report(value):
    """The build report: the JSON `morphkit build --report` writes (schema/build-report.schema.json),
    parsed, plus "glb": the .glb's bytes when no output was given (else None)."""
    text, glb = value
    report = _json.loads(text)
    report["glb"] = glb
    report["json"] = text  # build() takes it off (for its report= file)
    return report


def _path(value, what):
    """A str or os.PathLike as str; a UsageError for anything else, an empty path or a NUL byte in it."""
    if not isinstance(value, (str, os.PathLike)):
        raise UsageError(f"{what} must be a path (str or os.PathLike), not {type(value).__name__} {value!r}", option=what)
    text = os.fspath(value)
    if not isinstance(text, str) or "\0" in text:
        raise UsageError(f"{what} must be a str path without NUL bytes", option=what)
    if not text:
        raise UsageError(f"{what} must not be an empty path", option=what)
    return text


def _text(value, what, empty=True):
    """A name (of a mesh, clip, target, glob, spec): a str without NUL bytes, else a UsageError."""
    if not isinstance(value, str):
        raise UsageError(f"{what} must be a str, not {type(value).__name__} {value!r}", option=what)
    if "\0" in value:
        raise UsageError(f"{what} must not contain a NUL byte: {value!r}", option=what)
    if not empty and not value:
        raise UsageError(f"{what} must not be empty", option=what)
    return value


def _texts(value, what, empty=True):
    """A name or a list of names (a list, tuple or other iterable of str; not a mapping) as a list."""
    if isinstance(value, str):
        return [_text(value, what, empty)]
    if isinstance(value, (bytes, bytearray, dict)) or not hasattr(value, "__iter__"):
        raise UsageError(f"{what} must be a str or a list of str, not {type(value).__name__} {value!r}", option=what)
    return [_text(v, what, empty) for v in value]


def _flag(value, what):
    if isinstance(value, _np.bool_):
        value = bool(value)
    if not isinstance(value, bool):
        raise UsageError(f"{what} must be True or False, not {type(value).__name__} {value!r}", option=what)
    return value


def _number(value, what):
    """An int or float as a float for the library to check (an int beyond a double's range becomes
    +-inf, which every range refuses); bool and other types are a UsageError."""
    if isinstance(value, _np.generic):  # numpy's scalars: as Python's
        value = value.item()
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UsageError(f"{what} must be a number, not {type(value).__name__} {value!r}", option=what)
    try:
        return float(value)
    except OverflowError:
        return float("inf") if value > 0 else float("-inf")


def _mesh(value):
    """mesh=: None (the only mesh with targets), a name or an index >= 0, as the library takes it."""
    if value is None:
        return ""
    if isinstance(value, _np.integer):
        value = int(value)
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 0:
            raise UsageError(f"mesh must be a name or an index >= 0, not {value}", option="mesh")
        return str(value)
    return _text(value, "mesh", empty=False)


def _check_options(options, allowed, call="build"):
    """Unknown keywords are a UsageError with the nearest known ones; the values are the library's to
    check. Paths become str, a single capture take a list."""
    for key in options:
        if key not in allowed:
            near = _difflib.get_close_matches(key, sorted(allowed), n=3, cutoff=0.6)
            near += [name for name in sorted(allowed) if name.startswith(key) and name not in near]
            hint = f"did you mean {' or '.join(near[:3])}?" if near else f"see help(morphkit.{call})"
            raise UsageError(f"unknown option {key}", hint=hint, option=key)
    for key, value in options.items():  # numpy's scalars (np.float32(0.01), np.int64(4), np.bool_) as Python's
        if isinstance(value, _np.generic):
            options[key] = value.item()
    captures = options.get("captures")
    if isinstance(captures, (str, os.PathLike)):
        options["captures"] = [captures]
    if isinstance(options.get("timeline"), dict):  # the timeline file's JSON, in memory
        try:
            options["timeline_text"] = _json.dumps(options.pop("timeline"), allow_nan=False)
        except (TypeError, ValueError, RecursionError) as e:  # object(), NaN, nested past Python's stack
            raise UsageError(f"timeline (a dict) is not JSON: {type(e).__name__}: {e}", option="timeline",
                             hint="a timeline dict holds what a timeline file holds (docs/timeline.md)") from None
    for key in _PATHS:  # every path row of the table (timeline, capture_map, speech, materials, ...)
        if isinstance(options.get(key), os.PathLike):
            options[key] = os.fspath(options[key])
    if isinstance(options.get("captures"), (list, tuple)):
        options["captures"] = [os.fspath(c) if isinstance(c, os.PathLike) else c for c in options["captures"]]
    return options


def _array(value, what, dtype, columns=None):
    """A contiguous 1-D array of `dtype` from `value` of shape (N, columns) (or (N,) when columns is
    None); InputError for any other shape or for values that are not numbers."""
    try:
        a = _np.asarray(value)
    except (TypeError, ValueError) as e:
        raise InputError(f"{what} is not an array: {e}") from None
    if a.dtype.kind not in "biuf":
        raise InputError(f"{what} must hold numbers, not {a.dtype}")
    if columns is None:
        if a.ndim != 1:
            raise InputError(f"{what} must have shape (N,), not {a.shape}")
    elif a.ndim != 2 or a.shape[1] != columns:
        raise InputError(f"{what} must have shape (N, {columns}), not {a.shape}")
    if _np.dtype(dtype).kind in "iu":
        if a.dtype.kind == "f" and (not _np.all(_np.isfinite(a)) or _np.any(a != _np.round(a))):
            raise InputError(f"{what} must hold whole numbers")
        low = -1 if _np.dtype(dtype).kind == "i" else 0
        if a.size and (a.min() < low or a.max() > _np.iinfo(dtype).max):
            raise InputError(f"{what} has a value outside {low}..{_np.iinfo(dtype).max}")
    return _np.ascontiguousarray(a, dtype=dtype).reshape(-1)


def _mesh_arrays(neutral):
    unknown = set(neutral) - {"positions", "normals", "texcoords", "faces", "face_sizes", "indices",
                              "normal_indices", "texcoord_indices", "face_materials", "materials"}
    if unknown:
        raise UsageError(f"unknown neutral key(s): {', '.join(sorted(unknown))}")
    if "positions" not in neutral:
        raise InputError("the neutral has no 'positions'")
    out = {"positions": _array(neutral["positions"], "neutral positions", _np.float32, 3)}
    if neutral.get("normals") is not None:
        out["normals"] = _array(neutral["normals"], "neutral normals", _np.float32, 3)
    if neutral.get("texcoords") is not None:
        out["texcoords"] = _array(neutral["texcoords"], "neutral texcoords", _np.float32, 2)
    if "faces" in neutral:
        if "face_sizes" in neutral or "indices" in neutral:
            raise UsageError("give faces, or face_sizes and indices, not both")
        faces = _np.asarray(neutral["faces"])
        if faces.ndim != 2 or faces.shape[1] < 3:
            raise InputError(f"neutral faces must have shape (F, K), K >= 3 corners, not {faces.shape}")
        out["indices"] = _array(faces.reshape(-1), "neutral faces", _np.uint32)
        out["face_sizes"] = _np.full(faces.shape[0], faces.shape[1], dtype=_np.uint32)
    else:
        if "face_sizes" not in neutral or "indices" not in neutral:
            raise InputError("the neutral needs faces, or face_sizes and indices")
        out["face_sizes"] = _array(neutral["face_sizes"], "neutral face_sizes", _np.uint32)
        out["indices"] = _array(neutral["indices"], "neutral indices", _np.uint32)
    for key in ("normal_indices", "texcoord_indices"):
        if neutral.get(key) is not None:
            out[key] = _array(neutral[key], "neutral " + key, _np.uint32)
    if neutral.get("face_materials") is not None:
        out["face_materials"] = _array(neutral["face_materials"], "neutral face_materials", _np.int32)
    materials = []
    given = neutral.get("materials") or []
    if not isinstance(given, (list, tuple)):
        raise UsageError(f"neutral materials must be a list of names or dicts, not {type(given).__name__} {given!r}",
                         option="neutral['materials']")
    for m in given:
        if isinstance(m, str):
            m = {"name": m}
        if not isinstance(m, dict):
            raise UsageError(f"neutral materials: each must be a name or a dict, not {type(m).__name__} {m!r}",
                             option="neutral['materials']")
        m = dict(m)
        unknown = set(m) - {"name", "color", "texture"}
        if unknown:
            raise UsageError(f"neutral materials: unknown key(s) {', '.join(sorted(map(str, unknown)))}",
                             option="neutral['materials']", hint="a material is {name, color, texture}")
        m["name"] = _text(m.get("name", ""), "neutral['materials'] (a name)")
        if "color" in m:
            color = m["color"]
            if isinstance(color, (str, bytes, dict)) or not hasattr(color, "__iter__"):
                raise UsageError(f"neutral material {m['name']!r}: color must be 3 or 4 numbers, not {color!r}",
                                 option="neutral['materials']")
            color = [_number(c, "neutral['materials'] (a color)") for c in color]
            if len(color) not in (3, 4):  # (the library refuses NaN and infinity)
                raise UsageError(f"neutral material {m['name']!r}: color must be 3 or 4 numbers, not {color!r}",
                                 option="neutral['materials']")
            m["color"] = color + [1.0] * (4 - len(color))
        if m.get("texture") is not None:
            m["texture"] = _path(m["texture"], "neutral['materials'] (a texture)")
        materials.append(m)
    out["materials"] = materials
    return out


def _target_arrays(name, value):
    if isinstance(value, dict):
        unknown = set(value) - {"positions", "indices", "deltas", "normals"}
        if unknown:
            raise UsageError(f"target {name!r}: unknown key(s): {', '.join(sorted(unknown))}")
        out = {"name": name}
        if value.get("positions") is not None:
            out["positions"] = _array(value["positions"], f"target {name!r} positions", _np.float32, 3)
        if value.get("indices") is not None or value.get("deltas") is not None:
            out["indices"] = _array(value.get("indices", []), f"target {name!r} indices", _np.uint32)
            out["deltas"] = _array(value.get("deltas", _np.zeros((0, 3))), f"target {name!r} deltas", _np.float32, 3)
        if value.get("normals") is not None:
            out["normals"] = _array(value["normals"], f"target {name!r} normals", _np.float32, 3)
        return out
    return {"name": name, "positions": _array(value, f"target {name!r} positions", _np.float32, 3)}


def build(neutral, targets=(), output=None, *, name=None, targets_dir=None, exclude=(), report=None, **options):
    """Build a glTF file with one morph target per expression, as ``morphkit build`` does.

    neutral: the neutral OBJ's path, or a dict of numpy arrays:
        positions (N, 3) float; faces (F, K) int (K corners per face: 3 for triangles), or
        face_sizes (F,) and indices (sum of face_sizes,) for mixed polygons; optional normals (M, 3)
        and texcoords (T, 2) (OBJ convention, v up), one per position unless normal_indices /
        texcoord_indices give one index per corner; face_materials (F,) int (-1: none) into
        materials, a list of names or dicts {"name", "color": (r, g, b[, a]), "texture": path}.
    targets: a dict name -> the target's OBJ path (with a path neutral), a list of paths (each named
        after its file stem, as --target PATH) or one path, or name -> (N, 3) positions,
        or name -> {"indices": (K,), "deltas": (K, 3)} (sparse offsets from the neutral) with
        optional "normals" (M, 3) (with an array neutral). A list of (name, value) pairs keeps
        its order too.
    output: a .glb or .gltf path, written atomically; None: nothing is written and the report's
        "glb" holds the .glb file's bytes.
    name: of the glTF mesh and node (default: the output's stem, else "mesh").
    targets_dir: a folder (or a list of them) whose every .obj but the neutral is a target, in name
        order, after `targets` (as --targets-dir).
    exclude: shell globs of file names that targets_dir leaves out, e.g. ["identity*"] (as
        --exclude); an exclusion that leaves a folder without targets is an InputError.
    report: also write the build report to this JSON file (as --report), on failure too.

    Options (the library's option table, as ``morphkit build --help`` shows it; ``captures`` is
    --capture, a list of takes; ``trim`` is (start, end) seconds; ``timeline`` may also be a dict
    holding what a timeline file holds, docs/timeline.md):
{options}

    Returns the build report, the JSON ``morphkit build --report`` writes
    (schema/build-report.schema.json) as a dict: ok, exitCode, options (every option as it ran), files,
    counts (vertices, triangles, primitives, targets, clips), bytes (input, output, byCategory),
    quantization, captures, rig, warnings, timings; plus glb: the .glb's bytes without an output.

    Raises UsageError, InputError or OutputError (subclasses of morphkit.Error).
    """
    options = _check_options(dict(options), _OPTIONS)
    output = "" if output is None else _path(output, "output")
    name = "" if name is None else _text(name, "name")
    report = None if report is None else _path(report, "report")
    if isinstance(targets, (str, os.PathLike)):  # one path, as a list of one
        targets = [targets]
    if isinstance(targets, dict):
        pairs = list(targets.items())
    elif isinstance(targets, (list, tuple)) or (hasattr(targets, "__iter__") and not isinstance(targets, (bytes, bytearray))):
        pairs = list(targets)
    else:
        raise UsageError(f"targets must be a dict, a list of paths or of (name, value) pairs, not "
                         f"{type(targets).__name__} {targets!r}", option="targets")
    # A list of paths (--target PATH): each named after its file stem.
    pairs = [(pathlib.PurePath(p).stem, p) if isinstance(p, (str, os.PathLike)) else p for p in pairs]
    for pair in pairs:
        if not (isinstance(pair, tuple) and len(pair) == 2):
            raise UsageError(f"targets: each item must be a path or a (name, value) pair, not {pair!r}",
                             option="targets", hint="give a dict {name: path}, a list of paths or of (name, path)")
        _text(pair[0], "targets (a target's name)")
    report_checked = False  # a report whose own path is wrong is not written
    try:
        if isinstance(neutral, (str, os.PathLike)):
            neutral_path = _path(neutral, "neutral")
            files = []
            for target_name, path in pairs:
                if not isinstance(path, (str, os.PathLike)):
                    raise UsageError(f"target {target_name!r}: a path neutral takes target paths, not "
                                     f"{type(path).__name__} {path!r}", option="targets")
                files.append((target_name, _path(path, "targets")))
            if targets_dir is None:
                dirs = []
            elif isinstance(targets_dir, (str, os.PathLike)):
                dirs = [targets_dir]
            elif isinstance(targets_dir, (list, tuple)):
                dirs = list(targets_dir)
            else:
                raise UsageError(f"targets_dir must be a folder or a list of folders, not {type(targets_dir).__name__} "
                                 f"{targets_dir!r}", option="targets_dir")
            globs = [] if exclude is None else _texts(exclude, "exclude", empty=False)
            if globs and not dirs:
                raise UsageError("exclude applies to targets_dir, and none was given", option="exclude")
            for folder in dirs:
                listed = _morphkit.targets_in_dir(_path(folder, "targets_dir"), neutral_path, globs)
                if listed and isinstance(listed[0], dict):
                    _finish((listed[0], None, []))
                files += [tuple(t) for t in listed]
            if report is not None:
                captures = options.get("captures") if isinstance(options.get("captures"), list) else []
                inputs = [neutral_path] + [p for _, p in files] + [c for c in captures if isinstance(c, str)]
                inputs += [options[k] for k in _PATHS if isinstance(options.get(k), str)]
                _finish((_morphkit.check_report(report, output, inputs), None, []))
                report_checked = True
            result = _report(_finish(_morphkit.build_files(neutral_path, files, output, name, options)))
        else:
            if not isinstance(neutral, dict):
                raise UsageError("neutral must be an OBJ path or a dict of arrays (see help(morphkit.build)), not "
                                 f"{type(neutral).__name__} {neutral!r}", option="neutral")
            if targets_dir is not None:
                raise UsageError("targets_dir takes a path neutral (an OBJ), not arrays", option="targets_dir")
            if report is not None:
                _finish((_morphkit.check_report(report, output, []), None, []))
                report_checked = True
            for n, v in pairs:
                if isinstance(v, (str, os.PathLike)):
                    raise UsageError(f"neutral is a dict of arrays, so target {n!r} must be arrays too, not the path "
                                     f"{os.fspath(v)!r}", option="targets", hint="give the neutral's OBJ path instead")
            arrays = [_target_arrays(n, v) for n, v in pairs]
            result = _report(_finish(_morphkit.build_arrays(_mesh_arrays(neutral), arrays, output, name, options)))
    except Error as e:
        if report is not None and report_checked:
            kind = {UsageError: "usage", InputError: "input", OutputError: "output"}[type(e)]
            _write_report(report, _morphkit.failure_report(output, kind, e.file, e.line, e.message, e.hint))
        raise
    if report is not None:
        _write_report(report, result.pop("json"))
    else:
        result.pop("json")
    return result


def _write_report(path, text):
    """The library's report text, written next to its name and renamed (never half a file)."""
    path = _path(path, "report")
    tmp = path + ".tmp"
    try:
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except OSError as e:
        with _contextlib.suppress(OSError):
            os.unlink(tmp)
        raise OutputError(f"could not write the report: {e.strerror}", path, option="report") from None


def build_rig(rig, output=None, *, name=None, **options):
    """Build from a rig file (docs/rig.md, schema/rig.schema.json), as ``morphkit build --rig RIG``
    does: the file holds the neutral, the targets, the options, the animation and the rig
    operations (in-betweens, correctives, splits, mirrors); paths in it are relative to it.

    output: a .glb or .gltf path, written atomically; None: nothing is written and the report's
        "glb" holds the .glb file's bytes.
    name: of the glTF mesh and node (default: the rig file's "name", else the output's stem, else
        "mesh").
    Options the rig file cannot hold: threads, fsync and the limits (max_input_bytes, ...); any
        other option is a UsageError (set it in the rig file):
{overrides}

    Returns the report build() returns; raises UsageError, InputError or OutputError.
    """
    options = _check_options(dict(options), _OPTIONS, "build_rig")
    output = "" if output is None else _path(output, "output")
    name = "" if name is None else _text(name, "name")
    result = _report(_finish(_morphkit.build_rig(_path(rig, "rig"), output, name, options)))
    result.pop("json")
    return result


class _Input:
    """A path as it is, or bytes (a .glb, or a .gltf with embedded data) in a private temporary file
    whose name errors show as "<bytes>"."""

    def __init__(self, source, what="source"):
        self.source, self.tmp, self.what = source, None, what

    def __enter__(self):
        if isinstance(self.source, (bytes, bytearray, memoryview)):
            data = bytes(self.source)
            suffix = ".glb" if data[:4] == b"glTF" else ".gltf"
            self.tmp = _tempfile.TemporaryDirectory(prefix="morphkit-")
            path = os.path.join(self.tmp.name, "input" + suffix)
            with open(path, "wb") as f:
                f.write(data)
            return path
        if not isinstance(self.source, (str, os.PathLike)):
            raise UsageError(f"{self.what} must be a path or bytes, not {type(self.source).__name__} {self.source!r}",
                             option=self.what)
        return _path(self.source, self.what)

    def __exit__(self, kind, error, trace):
        if self.tmp is not None:
            if isinstance(error, Error) and error.file.startswith(self.tmp.name):
                error.file = "<bytes>"
                error.args = (str(error).replace(self.tmp.name + os.sep + "input.glb", "<bytes>")
                              .replace(self.tmp.name + os.sep + "input.gltf", "<bytes>"),)
            self.tmp.cleanup()
        return False


def inspect(source, **limits):
    """What a .glb or .gltf file (from any tool) holds: the JSON ``morphkit inspect --json`` prints
    (schema/inspect-report.schema.json) as a dict: file, fileBytes, generator, extensionsUsed,
    extensionsRequired, bytes, quantization, meshes (name, primitives, targets with derived),
    animations. source: a path, or the file's bytes (what build(output=None) returns in "glb").
    {limits} Raises InputError for a missing or malformed file."""
    limits = _check_options(dict(limits), _LIMITS["inspect"], "inspect")
    with _Input(source) as path:
        return _json.loads(_finish(_morphkit.inspect(path, limits)))


def sample(source, clip=None, fps=None, **limits):
    """The morph weights of a glTF file's animations every frame, evaluated per the glTF spec (the
    numbers ``morphkit sample`` prints).

    source: a path or the file's bytes. clip: an animation's name; None: every animation with
    morph weights. fps: frames per second (default: each animation's extras.fps, else 24); frame k
    is at k / fps seconds.

    Returns a dict {clip name: (times, names, weights)}, in the file's order: times a (frames,)
    float64 array of seconds, names the target names (one per column), weights a (frames,
    len(names)) float64 array. Raises InputError when the file has no such animation (or none).
    {limits}"""
    limits = _check_options(dict(limits), _LIMITS["sample"], "sample")
    # 0 is the library's "not given" (each animation's extras.fps): a given fps must be positive; the
    # library refuses the rest (NaN, infinity) as `morphkit sample --fps` does.
    if fps is not None:
        fps = _number(fps, "fps")
        if fps <= 0:
            raise UsageError(f"fps must be a positive number, not {fps!r}", option="fps")
    fps = 0.0 if fps is None else fps
    clip = "" if clip is None else _text(clip, "clip", empty=False)
    with _Input(source) as path:
        clips = _finish(_morphkit.sample(path, clip, fps, limits))
        if not clips:
            raise InputError("no animation " + (f"named {clip!r}" if clip else "with morph weights"), path)
    return {name: (times, list(names), weights) for name, _fps, times, names, weights in clips}


def validate(*sources, warnings_as_errors=False, **limits):
    """Checks glTF files with the Khronos glTF-Validator pinned in morphkit's package.json (what
    ``morphkit validate --json`` prints; schema/validate-report.schema.json), as a dict: ok,
    exitCode, validator (its version) and one entry per file with its counts, messages (severity 0
    error .. 3 hint, code, where, message, source) and the URIs morphkit refused to read.

    sources: paths, or a file's bytes. A file with errors does not raise: its entry says so and
    "ok" is False (exitCode 3); warnings_as_errors=True makes warnings do the same (exitCode 5).
    Needs Node.js and the checkout's node_modules (MORPHKIT_VALIDATOR, MORPHKIT_NODE override the
    paths); raises ToolError when they are missing, InputError for a file that cannot be read.
    {limits} They bound the files and what a .gltf names."""
    if len(sources) == 1 and isinstance(sources[0], (list, tuple)):
        sources = tuple(sources[0])
    if not sources:
        raise UsageError("validate() needs at least one file", option="sources")
    _flag(warnings_as_errors, "warnings_as_errors")
    with _contextlib.ExitStack() as stack:
        paths = [stack.enter_context(_Input(source, "sources")) for source in sources]
        return _json.loads(_finish(_morphkit.validate(paths, warnings_as_errors,
                                                      _check_options(dict(limits), _LIMITS["validate"], "validate"))))


def _files(value, output):
    """An edit's result: its dict, the written files' bytes under "files" as {path: bytes}, and with no
    output the .glb's bytes as "glb" (else None)."""
    files = {path: data for path, data in value.pop("files")}
    value["files"] = files
    value["glb"] = next(iter(files.values())) if not output and files else None
    return value


def extract(source, output_dir=None, *, mesh=None, scale=1.0, **limits):
    """A glTF mesh's base, targets and weight clips as OBJ and timeline files that build() reads back,
    as ``morphkit extract`` writes them (docs/editing.md).

    source: a .glb/.gltf path, or its bytes. output_dir: the folder to write into (created when
    missing); None: nothing is written. mesh: by name or index (default: the only mesh with targets).
    scale: multiplies the positions and deltas written. {limits}

    Returns a dict: mesh, primitives, vertices, targets (names in the file's order), target_files,
    clip_files, neutral_file, dequantized, files ({path: bytes}, written or not)."""
    limits = _check_options(dict(limits), _LIMITS["extract"], "extract")
    output_dir = "" if output_dir is None else _path(output_dir, "output_dir")
    mesh, scale = _mesh(mesh), _number(scale, "scale")
    with _Input(source) as path:
        value = _finish(_morphkit.extract(path, output_dir, mesh, scale, limits))
    files = {p: data for p, data in value.pop("files")}
    value["files"] = files
    return value


def animate(source, output=None, *, mesh=None, replace_clips=False, **options):
    """Add weight clips to a mesh of an existing glTF file (any tool's), as ``morphkit animate`` does;
    everything else is kept as written (docs/editing.md).

    source: a .glb/.gltf path, or its bytes. output: a .glb or .gltf path; None: nothing is written and
    "glb" holds the .glb's bytes. mesh: by name or index. replace_clips: remove every weights channel
    driving the mesh first. Options: build()'s clip options and limits (timeline (a file), frames,
    fps, interpolation, bake, captures, capture_map, fit, fit_tolerance, clip_name, capture_format,
    trim, timecode_fps, strict, max_*), checked by the library as build's are.

    Returns a dict: mesh, added, removed, channels_removed, files ({path: bytes}), glb."""
    if isinstance(options.get("timeline"), dict):
        raise UsageError("animate takes a timeline file, not a dict", option="timeline", hint="write it to a file")
    options = _check_options(dict(options), _ANIMATE, "animate")
    output = "" if output is None else _path(output, "output")
    _flag(replace_clips, "replace_clips")
    mesh = _mesh(mesh)
    with _Input(source) as path:
        value = _finish(_morphkit.animate(path, output, mesh, replace_clips, options))
    return _files(value, output)


def _pairs(value, what, paths=True):
    """{name: value} or [(name, value), ...] -> ["NAME=VALUE", ...] (the library's spec form); each value
    a path (add, replace) or a name (rename)."""
    if value is None:
        return []
    if isinstance(value, dict):
        items = list(value.items())
    elif isinstance(value, (list, tuple)):
        items = list(value)
    else:
        raise UsageError(f"{what} must be a dict {{name: {'path' if paths else 'name'}}}, not "
                         f"{type(value).__name__} {value!r}", option=what)
    out = []
    for item in items:
        if not (isinstance(item, tuple) and len(item) == 2):
            raise UsageError(f"{what}: expected {{name: value}} or (name, value) pairs, not {item!r}", option=what)
        name, v = item
        name = _text(name, what, empty=False)
        if "=" in name:
            raise UsageError(f"{what}: a name with '=' cannot be given from Python (the spec syntax): {name!r}",
                             option=what)
        out.append(f"{name}={_path(v, what) if paths else _text(v, what, empty=False)}")
    return out


def _combines(combine):
    """combine= as the CLI's NAME=W1*A+W2*B specs: a dict {name: {target: weight}} or the specs; the
    library checks the names and weights as it checks --combine's."""
    if combine is None:
        return []
    if isinstance(combine, dict):
        specs = []
        for name, mix in combine.items():
            name = _text(name, "combine", empty=False)
            if not isinstance(mix, dict) or not mix:
                raise UsageError(f"combine[{name!r}] must be a non-empty dict {{target: weight}}, not {mix!r}",
                                 option="combine")
            weights = {}
            for target, weight in mix.items():
                target = _text(target, "combine", empty=False)
                weights[target] = _number(weight, f"combine[{name!r}][{target!r}]")
                if any(c in target + name for c in "+*="):
                    raise UsageError(f"combine[{name!r}]: a name with '+', '*' or '=' cannot be combined from Python "
                                     "(the spec syntax); rename it first", option="combine")
            # "1e+20" would split at its '+': exponents are written without it
            specs.append(f"{name}=" + "+".join(format(w, ".17g").replace("e+", "e") + f"*{t}"
                                               for t, w in weights.items()))
        return specs
    return _texts(combine, "combine", empty=False)


def targets(source, output=None, *, mesh=None, add=None, replace=None, remove=(), rename=None, rename_maps=(),
            reorder=None, scale=1.0, combine=None, add_visemes=None, **limits):
    """Edit a mesh's morph targets in an existing glTF file, as ``morphkit targets`` does (in this
    order: replace, remove, rename, add, reorder); clips are remapped, everything else kept.

    source: a .glb/.gltf path, or its bytes. output: a .glb or .gltf path; None: nothing is written and
    "glb" holds the .glb's bytes. add, replace: {name: shape OBJ} (extract's neutral topology);
    remove: names; rename: {old: new}; rename_maps: JSON files {"old": "new"}; reorder: every
    target's name in the new order; scale: the scale the shapes were extracted with. combine: new
    targets as weighted sums of existing ones, {name: {target: weight}} (or the CLI's
    "NAME=W1*A+W2*B" specs); add_visemes: "oculus" adds the 15 Oculus visemes made from ARKit
    targets (docs/speech.md), as ``--combine`` / ``--add-visemes`` do.

    Returns a dict: mesh, before, after, clips_remapped, files ({path: bytes}), glb. {limits}"""
    limits = _check_options(dict(limits), _LIMITS["targets"], "targets")
    output = "" if output is None else _path(output, "output")
    remove = _texts(remove, "remove", empty=False)
    if isinstance(rename_maps, (str, os.PathLike)):
        rename_maps = [rename_maps]
    if not isinstance(rename_maps, (list, tuple)):
        raise UsageError(f"rename_maps must be a path or a list of paths, not {type(rename_maps).__name__} "
                         f"{rename_maps!r}", option="rename_maps")
    maps = [_path(m, "rename_maps") for m in rename_maps]
    if reorder is not None and isinstance(reorder, str):
        raise UsageError(f"reorder must be a list of every target's name, not the str {reorder!r}", option="reorder",
                         hint=f"reorder=[{reorder!r}, ...]")
    order = "" if reorder is None else ",".join(_texts(reorder, "reorder", empty=False))
    if reorder is not None and not order:
        raise UsageError("reorder must name every target, not none", option="reorder")
    if any("," in n for n in ([] if reorder is None else reorder)):
        raise UsageError("reorder: a name with ',' cannot be reordered from Python (the spec syntax); rename it first",
                         option="reorder")
    visemes = [] if add_visemes is None else [_text(add_visemes, "add_visemes", empty=False)]
    mesh, scale = _mesh(mesh), _number(scale, "scale")
    with _Input(source) as path:
        value = _finish(_morphkit.targets(path, output, mesh, _pairs(add, "add"), _pairs(replace, "replace"), remove,
                                          _pairs(rename, "rename", paths=False), maps, order, scale, _combines(combine), visemes,
                                          limits))
    return _files(value, output)


build.__doc__ = build.__doc__.replace("{options}", _options_doc([row for row in _TABLE if "build" in row["commands"]]))
for _call in (inspect, sample, validate, extract, targets):  # the limit rows that name the command
    _call.__doc__ = _call.__doc__.replace(
        "{limits}", f"Keyword limits (docs/limits.md): {', '.join(sorted(_LIMITS[_call.__name__]))}.")
build_rig.__doc__ = build_rig.__doc__.replace(
    "{overrides}", _options_doc([row for row in _TABLE if row["rig_override"]]))


def batch(manifest, *, jobs=0, force=False, lines=None, job_timeout=0, job_memory=0, root=None, cores=0):
    """Run a batch manifest as ``morphkit batch`` does (docs/batch.md): every line one request of
    build, extract, animate or targets, each job in a child process of its own, outputs that are up
    to date skipped.

    manifest: a .jsonl path (its paths relative to it), or a list of requests (dicts or JSON
    strings) whose paths are relative to ``root`` (default: the working directory). jobs: at a time
    (0: one per core). force: rebuild up-to-date outputs. lines: only these manifest lines (1-based).
    job_timeout: seconds per job (0: none); job_memory: bytes of address space per job (0: none).
    cores: what jobs x threads stays within (0: the machine's).

    Returns one dict per line in manifest order, the JSON of ``--report``
    (schema/batch-report-line.schema.json): a failed job is a dict with status "failed", its
    "message" naming the file and line, not an exception. A manifest with no valid line raises
    UsageError."""
    if isinstance(manifest, (list, tuple)):
        for request in manifest:
            if not isinstance(request, (str, dict)):
                raise UsageError(f"manifest: each request must be a dict or a JSON str, not {type(request).__name__} "
                                 f"{request!r}", option="manifest")
            if isinstance(request, str):
                _text(request, "manifest")
        text = "\n".join(r if isinstance(r, str) else _json.dumps(r) for r in manifest) + "\n"
        name, base = "<list>", os.getcwd() if root is None else _path(root, "root")
    else:
        name, text, base = _path(manifest, "manifest"), "", ""
    if lines is None:
        lines = ()
    elif isinstance(lines, (str, bytes, dict)) or not hasattr(lines, "__iter__"):
        raise UsageError(f"lines must be a list of manifest line numbers, not {type(lines).__name__} {lines!r}",
                         option="lines")
    # Numbers as the library takes them (it checks their ranges, as for `morphkit batch`).
    wanted = [_number(n, "lines") for n in lines]
    reports = _finish(_morphkit.batch(name, text, base, _number(jobs, "jobs"), _flag(force, "force"), wanted,
                                      _number(job_timeout, "job_timeout"), _number(job_memory, "job_memory"),
                                      _number(cores, "cores")))
    return [_json.loads(line) for line in reports]
