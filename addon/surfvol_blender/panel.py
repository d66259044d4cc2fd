"""The N-panel tab "surfvol" in the 3D viewport."""
import textwrap

import bpy

from . import glyphs, native, operators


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
        layout.operator(operators.SURFVOL_OT_curvature.bl_idname, icon='MOD_SMOOTH')
        layout.operator(glyphs.SURFVOL_OT_curvature_glyphs.bl_idname, icon='CURVE_DATA')
        obj = context.active_object
        mesh = obj.data if obj is not None and obj.type == 'MESH' else None
        if mesh is not None and operators.COLOR_ATTRIBUTE in mesh.attributes:
            shading = context.space_data.shading
            column = layout.column(align=True)
            column.label(text=f"Shown: {operators.COLOR_ATTRIBUTE}", icon='GROUP_VCOL')
            if shading.type == 'SOLID':
                column.prop(shading, "color_type", text="")
        layout.label(text=f"surfvol {native.module.__version__}")

    @staticmethod
    def _draw_problem(context, box, message):
        """The message wrapped to the width of the sidebar."""
        width = max(20, int(context.region.width / (10 * context.preferences.view.ui_scale)))
        lines = textwrap.wrap(message, width)
        box.label(text=lines[0], icon='ERROR')
        for line in lines[1:]:
            box.label(text=line, icon='BLANK1')
