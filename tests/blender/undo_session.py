"""Undo/redo of surfvol.curvature, run by test_undo.py in a Blender with a
window (under Xvfb): in background mode Blender has no undo stack.

    blender --factory-startup --python undo_session.py -- ADDON_MODULE RESULT_JSON

Writes {"steps": [...], "error": traceback or null} to RESULT_JSON, then
exits (sys.exit: wm.quit_blender waits for an event loop turn that, in
Blender 4.x without input events, never comes).
"""
import json
import sys
import traceback

import bpy


def state():
    """The active object's name and its curv_* attributes."""
    obj = bpy.context.active_object
    return obj.name, sorted(a.name for a in obj.data.attributes if a.name.startswith("curv_"))


def run(addon_module):
    steps = []
    assert bpy.ops.preferences.addon_enable(module=addon_module) == {'FINISHED'}
    bpy.ops.mesh.primitive_uv_sphere_add()
    bpy.ops.ed.undo_push(message="Sphere")
    # execution context, undo=True: push an undo step like a click in the UI does
    assert bpy.ops.surfvol.curvature('EXEC_DEFAULT', True) == {'FINISHED'}
    steps.append(("operator", *state()))
    bpy.ops.ed.undo()
    steps.append(("undo", *state()))
    bpy.ops.ed.redo()
    steps.append(("redo", *state()))
    return steps


def main():
    addon_module, result_path = sys.argv[sys.argv.index("--") + 1:]
    result = {"steps": None, "error": None}
    try:
        result["steps"] = run(addon_module)
    except Exception:
        result["error"] = traceback.format_exc()
    with open(result_path, "w") as out:
        json.dump(result, out)
    sys.exit(0 if result["error"] is None else 1)


main()
