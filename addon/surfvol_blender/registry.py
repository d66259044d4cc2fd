"""The add-on's capabilities, in the order the sidebar and the menus show them.

Each module listed here provides
- ``CLASSES``: the bpy classes to register (operators, property groups, ...),
- ``MENU_ENTRIES``: pairs (name of a bpy.types menu, draw function appended to it),
- ``draw_panel(layout, context)``: its part of the "surfvol" sidebar tab.
Adding a capability is one line here; __init__ and panel need no change.
"""
from . import connectivity, curvature, feature_lines, glyphs, hatching, volume

MODULES = (curvature, glyphs, feature_lines, hatching, connectivity, volume)
