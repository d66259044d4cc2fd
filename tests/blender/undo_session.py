"""Undo/redo of a surfvol operator on a new mesh primitive, run by
support.undo_session in a Blender with a window (under Xvfb): in background
mode Blender has no undo stack.

    blender --factory-startup --python undo_session.py -- ADDON_MODULE OPERATOR PRIMITIVE RESULT_JSON

OPERATOR is e.g. "curvature" for bpy.ops.surfvol.curvature, PRIMITIVE e.g.
"torus" for bpy.ops.mesh.primitive_torus_add. Writes
{"steps": [[step, objects, attributes], ...], "error": traceback or null}
(before, operator, undo, redo; the scene's object names and the active
mesh's attribute names after each) to RESULT_JSON, then exits (sys.exit:
wm.quit_blender waits for an event loop turn that, in Blender 4.x without
input events, never comes).
"""
import json
import sys
import traceback

import bpy


def state():
    """The scene's object names and the active mesh's attribute names."""
    obj = bpy.context.active_object
    return sorted(o.name for o in bpy.data.objects), sorted(a.name for a in obj.data.attributes)


def run(addon_module, operator, primitive):
    assert bpy.ops.preferences.addon_enable(module=addon_module) == {'FINISHED'}
    getattr(bpy.ops.mesh, f"primitive_{primitive}_add")()
    bpy.ops.ed.undo_push(message="Mesh")
    steps = [("before", *state())]
    # execution context, undo=True: push an undo step like a click in the UI does
    assert getattr(bpy.ops.surfvol, operator)('EXEC_DEFAULT', True) == {'FINISHED'}
    steps.append(("operator", *state()))
    bpy.ops.ed.undo()
    steps.append(("undo", *state()))
    bpy.ops.ed.redo()
    steps.append(("redo", *state()))
    return steps


def main():
    addon_module, operator, primitive, result_path = sys.argv[sys.argv.index("--") + 1:]
    result = {"steps": None, "error": None}
    try:
        result["steps"] = run(addon_module, operator, primitive)
    except Exception:
        result["error"] = traceback.format_exc()
    with open(result_path, "w") as out:
        json.dump(result, out)
    sys.exit(0 if result["error"] is None else 1)


main()
