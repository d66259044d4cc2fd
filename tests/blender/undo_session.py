"""Undo/redo of a surfvol operator, run by support.undo_session in a Blender
with a window (under Xvfb): in background mode Blender has no undo stack.

    blender --factory-startup --python undo_session.py -- ADDON_MODULE OPERATOR PRIMITIVE RESULT_JSON [KEY=VALUE ...]

OPERATOR is e.g. "curvature" for bpy.ops.surfvol.curvature, run with the
string properties KEY=VALUE (e.g. filepath=ring.svc); PRIMITIVE e.g. "torus"
for a new bpy.ops.mesh.primitive_torus_add to run it on, or "none". Writes
{"steps": [[step, objects, attributes, faces], ...], "error": traceback or null}
(before, operator, undo, redo; the scene's object names, the active mesh's
attribute names and face count after each) to RESULT_JSON, then exits
(sys.exit: wm.quit_blender waits for an event loop turn that, in Blender 4.x
without input events, never comes).
"""
import json
import sys
import traceback

import bpy


def state():
    """The scene's object names, the active mesh's attribute names and its number of faces."""
    obj = bpy.context.active_object
    mesh = obj.data if obj is not None and obj.type == 'MESH' else None
    attributes = sorted(a.name for a in mesh.attributes) if mesh else []
    return sorted(o.name for o in bpy.data.objects), attributes, len(mesh.polygons) if mesh else 0


def run(addon_module, operator, primitive, properties):
    assert bpy.ops.preferences.addon_enable(module=addon_module) == {'FINISHED'}
    if primitive != "none":
        getattr(bpy.ops.mesh, f"primitive_{primitive}_add")()
    bpy.ops.ed.undo_push(message="Setup")
    steps = [("before", *state())]
    # execution context, undo=True: push an undo step like a click in the UI does
    assert getattr(bpy.ops.surfvol, operator)('EXEC_DEFAULT', True, **properties) == {'FINISHED'}
    steps.append(("operator", *state()))
    bpy.ops.ed.undo()
    steps.append(("undo", *state()))
    bpy.ops.ed.redo()
    steps.append(("redo", *state()))
    return steps


def main():
    addon_module, operator, primitive, result_path, *options = sys.argv[sys.argv.index("--") + 1:]
    properties = dict(option.split("=", 1) for option in options)
    result = {"steps": None, "error": None}
    try:
        result["steps"] = run(addon_module, operator, primitive, properties)
    except Exception:
        result["error"] = traceback.format_exc()
    with open(result_path, "w") as out:
        json.dump(result, out)
    sys.exit(0 if result["error"] is None else 1)


main()
