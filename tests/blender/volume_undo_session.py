"""Undo/redo of surfvol.volume_isosurface, and undo of surfvol.volume_object, run by test_volume.py in a Blender with
a window (under Xvfb): in background mode Blender has no undo stack.

    blender --factory-startup --python volume_undo_session.py -- ADDON_MODULE VOLUME RESULT_JSON

Writes {"steps": [[step, iso-surface object exists], ...], "error": traceback or null}.
"""
import json
import sys
import traceback

import bpy


def exists():
    return any("surfvol_volume_path" in obj for obj in bpy.data.objects)


def volume_object_exists():
    return any(obj.type == 'VOLUME' for obj in bpy.data.objects)


def run(addon_module, volume):
    assert bpy.ops.preferences.addon_enable(module=addon_module) == {'FINISHED'}
    bpy.ops.ed.undo_push(message="Start")
    steps = []
    assert bpy.ops.surfvol.volume_isosurface('EXEC_DEFAULT', True, filepath=volume, iso=0.6) == {'FINISHED'}
    steps.append(("operator", exists()))
    bpy.ops.ed.undo()
    steps.append(("undo", exists()))
    bpy.ops.ed.redo()
    steps.append(("redo", exists()))
    assert bpy.ops.surfvol.volume_object('EXEC_DEFAULT', True, filepath=volume) == {'FINISHED'}
    steps.append(("volume object", volume_object_exists()))
    bpy.ops.ed.undo()
    steps.append(("undo", volume_object_exists()))
    return steps


def main():
    addon_module, volume, result_path = sys.argv[sys.argv.index("--") + 1:]
    result = {"steps": None, "error": None}
    try:
        result["steps"] = run(addon_module, volume)
    except Exception:
        result["error"] = traceback.format_exc()
    with open(result_path, "w") as f:
        json.dump(result, f)
    sys.stdout.flush()
    sys.exit(0)


main()
