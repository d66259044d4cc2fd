"""Undo/redo of a surfvol operator (default surfvol.curvature), run by
test_undo.py and test_feature_lines.py in a Blender with a window (under
Xvfb): in background mode Blender has no undo stack.

    blender --factory-startup --python undo_session.py -- ADDON_MODULE RESULT_JSON [OPERATOR PREFIX PRIMITIVE]

OPERATOR (default curvature) runs on a new mesh PRIMITIVE (uv_sphere, or
cube); PREFIX (default curv_) selects the attributes that are compared.

Writes {"steps": [...], "error": traceback or null} to RESULT_JSON, then
exits (sys.exit: wm.quit_blender waits for an event loop turn that, in
Blender 4.x without input events, never comes).
"""
import json
import sys
import traceback

import bpy


def state(prefix):
    """The active object's name, its attributes starting with `prefix`, and its number of children."""
    obj = bpy.context.active_object
    return obj.name, sorted(a.name for a in obj.data.attributes if a.name.startswith(prefix)), len(obj.children)


def run(addon_module, operator, prefix, primitive):
    steps = []
    assert bpy.ops.preferences.addon_enable(module=addon_module) == {'FINISHED'}
    getattr(bpy.ops.mesh, f"primitive_{primitive}_add")()
    bpy.ops.ed.undo_push(message="Mesh")
    # execution context, undo=True: push an undo step like a click in the UI does
    assert getattr(bpy.ops.surfvol, operator)('EXEC_DEFAULT', True) == {'FINISHED'}
    steps.append(("operator", *state(prefix)))
    bpy.ops.ed.undo()
    steps.append(("undo", *state(prefix)))
    bpy.ops.ed.redo()
    steps.append(("redo", *state(prefix)))
    return steps


def main():
    addon_module, result_path, *operator = sys.argv[sys.argv.index("--") + 1:]
    operator, prefix, primitive = operator or ("curvature", "curv_", "uv_sphere")
    result = {"steps": None, "error": None}
    try:
        result["steps"] = run(addon_module, operator, prefix, primitive)
    except Exception:
        result["error"] = traceback.format_exc()
    with open(result_path, "w") as out:
        json.dump(result, out)
    sys.exit(0 if result["error"] is None else 1)


main()
