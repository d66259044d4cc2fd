"""Undo/redo of surfvol operators, run by test_undo.py and
test_connectivity.py in a Blender with a window (under Xvfb): in background
mode Blender has no undo stack.

    blender --factory-startup --python undo_session.py -- ADDON_MODULE RESULT_JSON [SCENARIO [FILE]]

SCENARIO: curvature (default), stripify, import_svc (FILE: a .svc file).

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


def strip_state():
    """The active object's name, face count and strip_* attributes."""
    obj = bpy.context.active_object
    return obj.name, len(obj.data.polygons), sorted(a.name for a in obj.data.attributes if a.name.startswith("strip_"))


def scene_state():
    """The names of the scene's objects and of all meshes."""
    return sorted(o.name for o in bpy.context.scene.objects), sorted(m.name for m in bpy.data.meshes)


# scenario: (setup, operator call, state)
SCENARIOS = {
    "curvature": (bpy.ops.mesh.primitive_uv_sphere_add, lambda path: bpy.ops.surfvol.curvature, state),
    "stripify": (bpy.ops.mesh.primitive_uv_sphere_add, lambda path: bpy.ops.surfvol.stripify, strip_state),
    "import_svc": (lambda: None, lambda path: lambda *args: bpy.ops.surfvol.import_svc(*args, filepath=path),
                   scene_state),
}


def run(addon_module, scenario, path):
    setup, operator, observe = SCENARIOS[scenario]
    steps = []
    assert bpy.ops.preferences.addon_enable(module=addon_module) == {'FINISHED'}
    setup()
    bpy.ops.ed.undo_push(message="Setup")
    # execution context, undo=True: push an undo step like a click in the UI does
    assert operator(path)('EXEC_DEFAULT', True) == {'FINISHED'}
    steps.append(("operator", *observe()))
    bpy.ops.ed.undo()
    steps.append(("undo", *observe()))
    bpy.ops.ed.redo()
    steps.append(("redo", *observe()))
    return steps


def main():
    addon_module, result_path, *rest = sys.argv[sys.argv.index("--") + 1:]
    scenario = rest[0] if rest else "curvature"
    path = rest[1] if len(rest) > 1 else None
    result = {"steps": None, "error": None}
    try:
        result["steps"] = run(addon_module, scenario, path)
    except Exception:
        result["error"] = traceback.format_exc()
    with open(result_path, "w") as out:
        json.dump(result, out)
    sys.exit(0 if result["error"] is None else 1)


main()
