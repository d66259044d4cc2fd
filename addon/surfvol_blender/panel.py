"""The N-panel tab "surfvol" in the 3D viewport."""
import textwrap

import bpy

from . import native, registry


class VIEW3D_PT_surfvol(bpy.types.Panel):
    """Runs the surfvol operators, or says why the native module is missing."""

    bl_label = "surfvol"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "surfvol"

    def draw(self, context):
        layout = self.layout
        if native.module is None:
            self._draw_problem(context, layout.box(), native.problem)
            return
        for module in registry.MODULES:
            module.draw_panel(layout, context)
        layout.label(text=f"surfvol {native.module.__version__}")

    @staticmethod
    def _draw_problem(context, box, message):
        """The message wrapped to the width of the sidebar."""
        width = max(20, int(context.region.width / (10 * context.preferences.view.ui_scale)))
        lines = textwrap.wrap(message, width)
        box.label(text=lines[0], icon='ERROR')
        for line in lines[1:]:
            box.label(text=line, icon='BLANK1')
