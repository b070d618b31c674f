# Imports a .glb/.gltf with Blender's own glTF importer (io_scene_gltf2) in background mode and
# prints one line, "MORPHKIT_RESULT {json}": shape key names per mesh object, action names, and per
# shape key the largest world-space displacement from the basis (metres for a file in metres).
#   blender -b --factory-startup --python tools/blender/import_report.py -- FILE
import json
import sys

import bpy
import numpy

# Debian 12's Blender 3.4 importer still uses numpy.bool, which numpy 1.24 removed: every import
# fails without this alias (a packaging mismatch, not a property of the file).
if not hasattr(numpy, "bool"):
    numpy.bool = bool


def main():
    path = sys.argv[sys.argv.index("--") + 1]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = {"file": path}
    try:
        bpy.ops.import_scene.gltf(filepath=path)
    except Exception as e:  # the importer reports unsupported extensions this way
        lines = [l.strip() for l in str(e).splitlines() if "Error" in l and "Traceback" not in l]
        result.update(status="error", error=(lines[-1] if lines else str(e).strip())[:300])
        return result
    shape_keys, displacements = {}, {}
    for ob in bpy.data.objects:
        if ob.type != "MESH" or not ob.data.shape_keys:
            continue
        blocks = ob.data.shape_keys.key_blocks
        shape_keys[ob.name] = [k.name for k in blocks]
        world = ob.matrix_world
        basis = [world @ v.co for v in blocks[0].data]
        for key in blocks[1:]:
            d = max(((world @ p.co) - b).length for p, b in zip(key.data, basis))
            displacements[key.name] = max(displacements.get(key.name, 0.0), d)
    result.update(status="loaded", shapeKeys=shape_keys, displacements=displacements,
                  actions=sorted(a.name for a in bpy.data.actions), blender=bpy.app.version_string)
    return result


# On a line of its own: Blender's tracebacks on stdout may lack a final newline.
print("\nMORPHKIT_RESULT " + json.dumps(main()))
