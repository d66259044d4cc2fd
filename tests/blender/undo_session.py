"""Undo/redo of surfvol.curvature (or, with OPERATOR "hatching", of
surfvol.hatching on a torus), run by test_undo.py in a Blender with a window
(under Xvfb): in background mode Blender has no undo stack.

    blender --factory-startup --python undo_session.py -- ADDON_MODULE RESULT_JSON [OPERATOR]

Writes {"steps": [...], "error": traceback or null} to RESULT_JSON, then
exits (sys.exit: wm.quit_blender waits for an event loop turn that, in
Blender 4.x without input events, never comes).
"""
import json
import sys
import traceback

import bpy


def curvature_state():
    """The active object's name and its curv_* attributes."""
    obj = bpy.context.active_object
    return obj.name, sorted(a.name for a in obj.data.attributes if a.name.startswith("curv_"))


def hatching_state():
    """The active object's name and the hatching objects made for it."""
    obj = bpy.context.active_object
    return obj.name, sorted(o.name for o in bpy.data.objects if o.get("surfvol_hatching_source") == obj.name)


def run(addon_module, operator):
    steps = []
    assert bpy.ops.preferences.addon_enable(module=addon_module) == {'FINISHED'}
    (bpy.ops.mesh.primitive_torus_add if operator == "hatching" else bpy.ops.mesh.primitive_uv_sphere_add)()
    state = hatching_state if operator == "hatching" else curvature_state
    bpy.ops.ed.undo_push(message="Mesh")
    # execution context, undo=True: push an undo step like a click in the UI does
    assert getattr(bpy.ops.surfvol, operator)('EXEC_DEFAULT', True) == {'FINISHED'}
    steps.append(("operator", *state()))
    bpy.ops.ed.undo()
    steps.append(("undo", *state()))
    bpy.ops.ed.redo()
    steps.append(("redo", *state()))
    return steps


def main():
    arguments = sys.argv[sys.argv.index("--") + 1:]
    addon_module, result_path = arguments[:2]
    operator = arguments[2] if len(arguments) > 2 else "curvature"
    result = {"steps": None, "error": None}
    try:
        result["steps"] = run(addon_module, operator)
    except Exception:
        result["error"] = traceback.format_exc()
    with open(result_path, "w") as out:
        json.dump(result, out)
    sys.exit(0 if result["error"] is None else 1)


main()
