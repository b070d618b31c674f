# Exports the active object's shape keys through morphkit's in-memory API (docs/library.md): the
# Basis is the neutral, every other shape key a target, each corner keeps its UV. No OBJ is written.
#   blender -b FILE.blend --python tools/blender/export_shape_keys.py -- OUT.glb [--frames N] [--quantize]
#   blender -b --factory-startup --python tools/blender/export_shape_keys.py -- OUT.glb --demo
# With --demo it first makes a subdivided cube with two shape keys ("bulge", "twist") to export.
# The morphkit module must be on Blender's Python path: PYTHONPATH=PREFIX/lib/python3.11/site-packages
# (or build/python in a build tree). Prints "MORPHKIT_RESULT {json}" with the build's report.
import json
import sys

import bpy
import numpy as np

import morphkit


def demo_object():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.mesh.primitive_cube_add(size=2)
    ob = bpy.context.active_object
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.subdivide(number_cuts=2)
    bpy.ops.object.mode_set(mode="OBJECT")
    ob.shape_key_add(name="Basis")
    base = np.array([v.co[:] for v in ob.data.vertices])
    bulge = ob.shape_key_add(name="bulge", from_mix=False)
    twist = ob.shape_key_add(name="twist", from_mix=False)
    for i, (x, y, z) in enumerate(base):
        bulge.data[i].co = (x * 1.2, y * 1.2, z) if z > 0.5 else (x, y, z)
        a = 0.4 * z
        twist.data[i].co = (x * np.cos(a) - y * np.sin(a), x * np.sin(a) + y * np.cos(a), z)
    return ob


def arrays_of(ob):
    """The mesh as morphkit's neutral arrays (glTF is Y-up, Blender Z-up) and its targets."""
    mesh = ob.data
    keys = mesh.shape_keys.key_blocks if mesh.shape_keys else []
    if len(keys) < 2:
        raise SystemExit(f"{ob.name}: no shape keys besides the Basis to export")

    def key_positions(key):
        co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
        key.data.foreach_get("co", co)
        co = co.reshape(-1, 3)
        return np.stack([co[:, 0], co[:, 2], -co[:, 1]], axis=1)  # Z-up -> Y-up

    face_sizes = np.empty(len(mesh.polygons), dtype=np.uint32)
    mesh.polygons.foreach_get("loop_total", face_sizes)
    indices = np.empty(len(mesh.loops), dtype=np.uint32)
    mesh.loops.foreach_get("vertex_index", indices)
    neutral = {"positions": key_positions(keys[0]), "face_sizes": face_sizes, "indices": indices}
    if mesh.uv_layers.active:  # one UV per corner, as Blender keeps them
        uv = np.empty(len(mesh.loops) * 2, dtype=np.float32)
        mesh.uv_layers.active.data.foreach_get("uv", uv)
        neutral["texcoords"] = uv.reshape(-1, 2)
        neutral["texcoord_indices"] = np.arange(len(mesh.loops), dtype=np.uint32)
    targets = [(key.name, key_positions(key)) for key in keys[1:]]
    return neutral, targets


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if not args:
        raise SystemExit("usage: blender -b FILE.blend --python export_shape_keys.py -- OUT.glb [--frames N] "
                         "[--quantize] [--demo]")
    ob = demo_object() if "--demo" in args else bpy.context.active_object
    if ob is None or ob.type != "MESH":
        raise SystemExit("the active object is not a mesh")
    frames = int(args[args.index("--frames") + 1]) if "--frames" in args else None
    neutral, targets = arrays_of(ob)
    report = morphkit.build(neutral, targets, output=args[0], name=ob.name, frames=frames,
                            quantize="--quantize" in args)
    print("MORPHKIT_RESULT " + json.dumps({"files": report["files"], **report["counts"],
                                           "outputBytes": report["bytes"]["output"],
                                           "names": [name for name, _ in targets]}))


main()
