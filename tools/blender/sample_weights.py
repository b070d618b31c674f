# Imports a .glb/.gltf with Blender's own glTF importer (background mode) and plays each clip: its
# action on the shape keys alone, the scene set to each time given, every shape key's value read. Prints one line,
# "MORPHKIT_RESULT {json}": {"status", "blender", "clips": {clip: {shapeKey: [weight per time]}}}.
#   blender -b --factory-startup --python tools/blender/sample_weights.py -- FILE TIMES.json
# TIMES.json: {clip: [seconds, ...]} (tests/e2e/engines.test.mjs takes them from `morphkit sample`).
# The importer keys frame = time * scene fps and names each action CLIP_OBJECT; a shape key without
# an F-curve in a clip stays at its rest value (0).
import json
import sys

import bpy
import numpy

# Debian 12's Blender 3.4 importer still uses numpy.bool (removed in numpy 1.24): see import_report.py.
if not hasattr(numpy, "bool"):
    numpy.bool = bool


def clip_of(action_name, object_names):
    for ob in object_names:
        if action_name.endswith("_" + ob):
            return action_name[: -len(ob) - 1]
    return None


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    path, times = args[0], json.load(open(args[1]))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    try:
        bpy.ops.import_scene.gltf(filepath=path)
    except Exception as e:
        return {"status": "error", "error": str(e).strip()[-300:]}
    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
    objects = [ob.name for ob in bpy.data.objects if ob.type == "MESH" and ob.data.shape_keys]
    clips = {}
    scene = bpy.context.scene
    for ob in bpy.data.objects:
        if ob.name not in objects:
            continue
        shape_keys = ob.data.shape_keys
        data = shape_keys.animation_data or shape_keys.animation_data_create()
        for track in list(data.nla_tracks):  # the importer stashes each clip in a track: play one alone
            data.nla_tracks.remove(track)
        for action in bpy.data.actions:
            clip = clip_of(action.name, [ob.name])
            if clip is None or clip not in times:
                continue
            data.action = action
            rows = {k.name: [] for k in shape_keys.key_blocks[1:]}
            for t in times[clip]:
                frame = t * fps
                scene.frame_set(int(frame // 1), subframe=frame - frame // 1)
                for k in shape_keys.key_blocks[1:]:
                    rows[k.name].append(k.value)  # what plays: the F-curve, within the key's slider range
            clips.setdefault(clip, {}).update(rows)
    return {"status": "loaded", "blender": bpy.app.version_string, "fps": fps, "clips": clips}


print("\nMORPHKIT_RESULT " + json.dumps(main()))
