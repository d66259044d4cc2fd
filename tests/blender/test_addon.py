"""Installation, registration and UI of the add-on."""
from pathlib import Path
from types import SimpleNamespace

import bpy
import pytest

import support


class RecordingLayout:
    """Stands in for a UILayout: records calls, returns itself for sub-layouts."""

    def __init__(self):
        self.calls = []

    def __getattr__(self, name):
        def record(*args, **kwargs):
            self.calls.append((name, args, kwargs))
            return self
        return record

    def texts(self, kind):
        """The first argument (operator id) or text= of every call of `kind`."""
        return [args[0] if args else kwargs.get("text") for name, args, kwargs in self.calls if name == kind]


def draw_panel(panel_class, context):
    layout = RecordingLayout()
    panel_class.draw(SimpleNamespace(layout=layout, _draw_problem=panel_class._draw_problem), context)
    return layout


def test_uses_the_bundled_module(addon, surfvol):
    assert surfvol.__name__ == f"{addon.name}.surfvol"
    assert Path(surfvol.__file__).parent == addon.directory / "surfvol"
    assert addon.package.native.problem is None


def test_bundled_openmesh_is_the_one_loaded(addon, surfvol):
    with open("/proc/self/maps") as maps:
        loaded = {line.split()[-1] for line in maps if "libOpenMeshCore" in line}
    assert loaded, "libOpenMeshCore is not mapped"
    assert all(Path(path).parent == addon.directory / "surfvol" for path in loaded), loaded


def test_operator_registered_with_undo(addon):
    operator = bpy.types.SURFVOL_OT_curvature
    assert operator.bl_idname == "surfvol.curvature"
    assert {'REGISTER', 'UNDO'} <= operator.bl_options
    properties = set(bpy.ops.surfvol.curvature.get_rna_type().properties.keys())
    assert {"normals", "vertex_weighting", "color_by", "color_percentile", "use_modifiers"} <= properties


def test_in_object_menu_for_f3_search(addon):
    entries = bpy.types.VIEW3D_MT_object._dyn_ui_initialize()
    assert addon.package.curvature.menu_entry in entries
    assert addon.package.glyphs.menu_entry in entries
    assert addon.package.hatching.menu_entry in entries
    assert addon.package.feature_lines.menu_entry in entries
    assert addon.package.feature_lines.edit_menu_entry in bpy.types.VIEW3D_MT_edit_mesh_vertices._dyn_ui_initialize()


def test_volume_operators_in_import_and_render_menus(addon):
    assert addon.package.volume.import_menu_entry in bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize()
    assert addon.package.volume.render_menu_entry in bpy.types.TOPBAR_MT_render._dyn_ui_initialize()


def test_panel_in_sidebar_tab(addon):
    panel = bpy.types.VIEW3D_PT_surfvol
    assert (panel.bl_space_type, panel.bl_region_type, panel.bl_category) == ('VIEW_3D', 'UI', "surfvol")
    context = SimpleNamespace(active_object=None, region=SimpleNamespace(width=300),
                              preferences=bpy.context.preferences)
    layout = draw_panel(panel, context)
    assert layout.texts("operator") == ["surfvol.curvature", "surfvol.curvature_glyphs", "surfvol.feature_lines",
                                        "surfvol.feature_edit", "surfvol.feature_edit", "surfvol.hatching",
                                        "surfvol.stripify", "surfvol.import_svc", "surfvol.export_svc",
                                        "surfvol.volume_isosurface", "surfvol.volume_raycast", "surfvol.volume_object"]


def test_panel_offers_the_viewport_colour_after_a_run(addon):
    obj = support.uv_sphere(1.0)
    support.curvature()
    shading = SimpleNamespace(type='SOLID', color_type='MATERIAL')
    context = SimpleNamespace(active_object=obj, space_data=SimpleNamespace(shading=shading),
                              region=SimpleNamespace(width=300), preferences=bpy.context.preferences)
    layout = draw_panel(bpy.types.VIEW3D_PT_surfvol, context)
    assert "Shown: curv_color" in layout.texts("label")
    assert ("prop", (shading, "color_type"), {"text": ""}) in layout.calls


def test_poll_needs_a_mesh_in_object_mode(addon):
    support.uv_sphere(1.0)
    assert bpy.ops.surfvol.curvature.poll()
    bpy.ops.object.mode_set(mode='EDIT')
    assert not bpy.ops.surfvol.curvature.poll()
    bpy.ops.object.mode_set(mode='OBJECT')
    bpy.ops.object.camera_add()
    assert not bpy.ops.surfvol.curvature.poll()


def test_poll_refuses_a_mesh_linked_from_a_library(addon, tmp_path):
    obj = support.uv_sphere(1.0)
    library = tmp_path / "library.blend"
    bpy.data.libraries.write(str(library), {obj.data})
    with bpy.data.libraries.load(str(library), link=True) as (source, target):
        target.meshes = [obj.data.name]
    linked = target.meshes[0]
    assert linked.library is not None
    obj.data = linked
    assert not bpy.ops.surfvol.curvature.poll()
    with pytest.raises(RuntimeError, match="is linked from a library"):
        bpy.ops.surfvol.curvature()


def test_report_gives_counts_and_time(addon, capfd):
    support.torus(1.0, 0.25, 48, 12)
    support.curvature()
    out = capfd.readouterr().out
    assert "surfvol: curvature of 'Torus': 576 vertices, 1,152 triangles in " in out
    assert " ms" in out.split("curvature of 'Torus'")[1].splitlines()[0]


def test_progress_forwarded_to_window_manager(addon):
    calls = []
    window_manager = SimpleNamespace(progress_begin=lambda lo, hi: calls.append(("begin", lo, hi)),
                                     progress_update=lambda value: calls.append(("update", value)),
                                     progress_end=lambda: calls.append(("end",)))
    with addon.package.operator_support.ProgressForwarder(window_manager) as progress:
        assert progress(0.5) is True
    assert calls == [("begin", 0.0, 1.0), ("update", 0.5), ("end",)]


def test_operator_forwards_the_module_progress(addon, monkeypatch):
    fractions = []

    class Recording(addon.package.operator_support.ProgressForwarder):
        def __call__(self, fraction):
            fractions.append(fraction)
            return super().__call__(fraction)

    monkeypatch.setattr(addon.package.curvature, "ProgressForwarder", Recording)
    support.uv_sphere(1.0)
    support.curvature()
    assert fractions and fractions == sorted(fractions) and fractions[-1] == pytest.approx(1.0)
