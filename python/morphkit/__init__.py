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

import json as _json
import os
import warnings as _warnings

import numpy as _np

from . import _morphkit

__version__ = _morphkit.version
__all__ = ["build", "build_rig", "inspect", "sample", "Error", "UsageError", "InputError", "OutputError", "MorphkitWarning"]


class Error(Exception):
    """A morphkit error: ``file`` (may be empty), ``line`` (0 when not applicable), ``message``
    (what is wrong) and ``hint`` (what to do, may be empty). ``str()`` reads like the CLI's
    ``FILE:LINE: message``."""

    def __init__(self, message, file="", line=0, hint=""):
        self.message, self.file, self.line, self.hint = message, file, line, hint
        where = f"{file}:{line}: " if file and line else (f"{file}: " if file else "")
        super().__init__(where + message + (f" (hint: {hint})" if hint else ""))


class UsageError(Error):
    """The call asked for something inconsistent: a bad option value, a duplicate name (CLI exit code 2)."""


class InputError(Error):
    """An input is missing, unreadable or malformed, a target does not correspond to the neutral, or an
    array has the wrong shape or an index out of range (CLI exit code 3)."""


class OutputError(Error):
    """The output could not be written (CLI exit code 4)."""


class MorphkitWarning(UserWarning):
    """Something morphkit ignored or changed, and why (the CLI's ``morphkit: warning:`` lines)."""


_KINDS = {"usage": UsageError, "input": InputError, "output": OutputError}

# Keyword options of build(): the CLI's option names with "_" for "-", and their allowed values.
_CHOICES = {
    "normals": ("auto", "none"),
    "sparse": ("auto", "always", "never"),
    "morph_rounding": ("delta", "position"),
    "normal_deltas": ("clamp", "float"),
    "compress": ("none", "meshopt", "draco"),
    "interpolation": ("linear", "hermite"),
    "capture_format": ("auto", "livelinkface", "csv", "a2f"),
    "fit": ("hermite", "linear", "none"),
}
_OPTIONS = set(_CHOICES) | {
    "scale", "delta_epsilon", "threads", "quantize", "position_bits", "position_error", "drop_unused_texcoords",
    "merge_materials", "timeline", "frames", "fps", "bake", "captures", "capture_map", "clip_name", "fit_tolerance",
    "trim", "timecode_fps", "strict", "fsync", "max_input_bytes", "max_side_file_bytes", "max_json_depth",
    "max_coordinate", "max_frames", "max_keys", "max_capture_columns", "allow_outside_paths",
}
_LIMITS = {"max_input_bytes", "max_side_file_bytes", "max_json_depth", "max_coordinate", "max_keys", "max_frames",
           "max_capture_columns", "allow_outside_paths"}


def _finish(outcome):
    """(error, value, warnings) from the C++ side -> value, warnings emitted, or the right exception."""
    error, value, warns = outcome
    for file, line, message in warns:
        where = f"{file}:{line}: " if file and line else (f"{file}: " if file else "")
        _warnings.warn(where + message, MorphkitWarning, stacklevel=3)
    if error is not None:
        raise _KINDS[error["kind"]](error["message"], error["file"], error["line"], error["hint"])
    return value


def _check_options(options, allowed):
    for key, value in options.items():
        if key not in allowed:
            raise UsageError(f"unknown option {key}", hint="see help(morphkit.build)")
        if key in _CHOICES and value is not None and value not in _CHOICES[key]:
            raise UsageError(f"{key} must be one of {', '.join(_CHOICES[key])}, not {value!r}")
    bits = options.get("position_bits")
    if bits is not None and not 8 <= bits <= 16:
        raise UsageError(f"position_bits must be 8..16, not {bits}")
    if options.get("position_error") is not None and bits is not None:
        raise UsageError("position_error and position_bits exclude each other")
    frames = options.get("frames")
    if frames is not None and not 1 <= frames <= 1000000:
        raise UsageError(f"frames must be 1..1000000, not {frames}")
    if options.get("timeline") is not None and frames is not None:
        raise UsageError("timeline and frames exclude each other")
    for key in ("fps", "bake", "timecode_fps"):
        if options.get(key) is not None and not options[key] > 0:
            raise UsageError(f"{key} must be a positive number, not {options[key]}")
    captures = options.get("captures")
    if isinstance(captures, (str, os.PathLike)):
        options["captures"] = [captures]
    if isinstance(options.get("timeline"), dict):  # the timeline file's JSON, in memory
        options["timeline_text"] = _json.dumps(options.pop("timeline"))
    for key in ("timeline", "capture_map"):
        if options.get(key) is not None:
            options[key] = os.fspath(options[key])
    if options.get("captures") is not None:
        options["captures"] = [os.fspath(c) for c in options["captures"]]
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
    for m in neutral.get("materials") or []:
        m = {"name": m} if isinstance(m, str) else dict(m)
        if "color" in m:
            color = [float(c) for c in m["color"]]
            if len(color) not in (3, 4):
                raise InputError(f"material {m.get('name', '')!r}: color needs 3 or 4 numbers")
            m["color"] = color + [1.0] * (4 - len(color))
        if m.get("texture") is not None:
            m["texture"] = os.fspath(m["texture"])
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


def build(neutral, targets=(), output=None, *, name=None, **options):
    """Build a glTF file with one morph target per expression, as ``morphkit build`` does.

    neutral: the neutral OBJ's path, or a dict of numpy arrays:
        positions (N, 3) float; faces (F, K) int (K corners per face: 3 for triangles), or
        face_sizes (F,) and indices (sum of face_sizes,) for mixed polygons; optional normals (M, 3)
        and texcoords (T, 2) (OBJ convention, v up), one per position unless normal_indices /
        texcoord_indices give one index per corner; face_materials (F,) int (-1: none) into
        materials, a list of names or dicts {"name", "color": (r, g, b[, a]), "texture": path}.
    targets: a dict name -> the target's OBJ path (with a path neutral), or name -> (N, 3) positions,
        or name -> {"indices": (K,), "deltas": (K, 3)} (sparse offsets from the neutral) with
        optional "normals" (M, 3) (with an array neutral). A list of (name, value) pairs keeps
        its order too.
    output: a .glb or .gltf path, written atomically; None: nothing is written and the report's
        "glb" holds the .glb file's bytes.
    name: of the glTF mesh and node (default: the output's stem, else "mesh").

    Options (defaults as in ``morphkit build --help``): scale, normals ("auto"/"none"), sparse
    ("auto"/"always"/"never"), delta_epsilon, threads, quantize, position_bits, position_error,
    morph_rounding ("delta"/"position"), normal_deltas ("clamp"/"float"), compress
    ("none"/"meshopt"/"draco"), drop_unused_texcoords, merge_materials; clips: timeline (a
    file, or a dict holding what such a file holds: docs/timeline.md), frames, interpolation ("linear"/"hermite"), fps, bake; capture takes: captures (a list
    of files), capture_map, capture_format, clip_name, fit, fit_tolerance, trim ((start, end)
    seconds), timecode_fps, strict; fsync; limits: max_input_bytes, max_side_file_bytes,
    max_json_depth, max_coordinate, max_frames, max_keys, max_capture_columns, allow_outside_paths.

    Returns a dict: files (written), glb (bytes, without an output), vertices, triangles,
    primitives, targets, clips, input_bytes, output_bytes, bytes_by_category, quantization (None,
    or step, max_base_error, max_morphed_error), captures, rig (per rig operation: op, source,
    targets, keys, max_error, fitted, unmatched; empty without one), warnings, seconds.

    Raises UsageError, InputError or OutputError (subclasses of morphkit.Error).
    """
    options = _check_options(dict(options), _OPTIONS)
    output = "" if output is None else os.fspath(output)
    name = "" if name is None else str(name)
    pairs = list(targets.items()) if isinstance(targets, dict) else list(targets)
    if isinstance(neutral, (str, os.PathLike)):
        files = []
        for target_name, path in pairs:
            if not isinstance(path, (str, os.PathLike)):
                raise UsageError(f"target {target_name!r}: a path neutral takes target paths, not arrays")
            files.append((str(target_name), os.fspath(path)))
        return _finish(_morphkit.build_files(os.fspath(neutral), files, output, name, options))
    if not isinstance(neutral, dict):
        raise UsageError("neutral must be an OBJ path or a dict of arrays (see help(morphkit.build))")
    arrays = [_target_arrays(str(n), v) for n, v in pairs]
    return _finish(_morphkit.build_arrays(_mesh_arrays(neutral), arrays, output, name, options))


def build_rig(rig, output=None, *, name=None, **options):
    """Build from a rig file (docs/rig.md, schema/rig.schema.json), as ``morphkit build --rig RIG``
    does: the file holds the neutral, the targets, the options, the animation and the rig
    operations (in-betweens, correctives, splits, mirrors); paths in it are relative to it.

    output: a .glb or .gltf path, written atomically; None: nothing is written and the report's
        "glb" holds the .glb file's bytes.
    name: of the glTF mesh and node (default: the rig file's "name", else the output's stem, else
        "mesh").
    Options the rig file cannot hold: threads, fsync and the limits (max_input_bytes, ...); any
        other option is a UsageError (set it in the rig file).

    Returns the dict build() returns; raises UsageError, InputError or OutputError.
    """
    options = _check_options(dict(options), _LIMITS | {"threads", "fsync"})
    output = "" if output is None else os.fspath(output)
    name = "" if name is None else str(name)
    return _finish(_morphkit.build_rig(os.fspath(rig), output, name, options))


def inspect(path, **limits):
    """What a .glb or .gltf file (from any tool) holds: a dict with the keys of
    ``morphkit inspect --json`` (file, fileBytes, generator, extensionsUsed, extensionsRequired, bytes,
    quantization, meshes (name, primitives, targets), animations). Keyword limits: max_input_bytes,
    max_json_depth, allow_outside_paths. Raises InputError for a missing or malformed file."""
    limits = _check_options(dict(limits), _LIMITS)
    return _finish(_morphkit.inspect(os.fspath(path), limits))


def sample(path, clip=None, fps=None, **limits):
    """The morph weights of one animation of a glTF file every frame, evaluated per the glTF spec
    (the numbers ``morphkit sample`` prints).

    clip: the animation's name; None: the file's first animation. fps: frames per second (default:
    the animation's extras.fps, else 24); frame k is at k / fps seconds.

    Returns (times, names, weights): times a (frames,) float64 array of seconds, names the target
    names (one per column), weights a (frames, len(names)) float64 array. Raises InputError when
    the file has no such animation (or none at all)."""
    limits = _check_options(dict(limits), _LIMITS)
    if fps is not None and not fps > 0:
        raise UsageError(f"fps must be a positive number, not {fps}")
    clips = _finish(_morphkit.sample(os.fspath(path), clip or "", float(fps or 0), limits))
    if not clips:
        raise InputError("no animation " + (f"named {clip!r}" if clip else "with morph weights"), os.fspath(path))
    _name, _fps, times, names, weights = clips[0]
    return times, list(names), weights
