"""surfvol for Blender: the surfvol native core's surface and volume tools.

Works as a legacy add-on (Blender 3.4+, ``bl_info``) and as an extension
(Blender 4.2+, ``blender_manifest.toml``; keep both versions in step); both
load the bundled native module through ``native``. The capabilities are listed
in ``registry``.
"""
bl_info = {
    "name": "surfvol",
    "author": "surfvol developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > surfvol; Object > surfvol ...",
    "description": "Surfaces and volumes from the surfvol native core: curvature, focal surfaces, "
    "feature lines, connectivity coding, volume splines",
    "category": "Mesh",
}

import bpy  # noqa: E402 (bl_info first, as Blender's add-on list expects)

from . import native, panel, registry  # noqa: E402


def _classes():
    return [cls for module in registry.MODULES for cls in module.CLASSES] + [panel.VIEW3D_PT_surfvol]


def _menu_entries():
    return [(getattr(bpy.types, menu), entry) for module in registry.MODULES for menu, entry in module.MENU_ENTRIES]


def register():
    for cls in _classes():
        bpy.utils.register_class(cls)
    for menu, entry in _menu_entries():
        menu.append(entry)
    if native.problem:
        print(f"{__package__}: {native.problem}")


def unregister():
    for menu, entry in reversed(_menu_entries()):
        menu.remove(entry)
    for cls in reversed(_classes()):
        bpy.utils.unregister_class(cls)
