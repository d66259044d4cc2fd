"""surfvol for Blender: curvature of meshes from the surfvol native core.

Works as a legacy add-on (Blender 3.4+, ``bl_info``) and as an extension
(Blender 4.2+, ``blender_manifest.toml``; keep both versions in step); both
load the bundled native module through ``native``.
"""
bl_info = {
    "name": "surfvol",
    "author": "surfvol developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > surfvol; Object > surfvol Curvature, surfvol Curvature Glyphs",
    "description": "Curvature of meshes (principal curvatures and directions, focal surfaces) from the surfvol "
    "native core",
    "category": "Mesh",
}

import bpy  # noqa: E402 (bl_info first, as Blender's add-on list expects)

from . import glyphs, native, operators, panel  # noqa: E402

_classes = (operators.SURFVOL_OT_curvature, glyphs.SURFVOL_OT_curvature_glyphs, panel.VIEW3D_PT_surfvol)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.VIEW3D_MT_object.append(operators.menu_entry)
    bpy.types.VIEW3D_MT_object.append(glyphs.menu_entry)
    if native.problem:
        print(f"{__package__}: {native.problem}")


def unregister():
    bpy.types.VIEW3D_MT_object.remove(glyphs.menu_entry)
    bpy.types.VIEW3D_MT_object.remove(operators.menu_entry)
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
