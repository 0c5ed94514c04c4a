"""The N-panel: 3D View > Sidebar > lightopt."""
from __future__ import annotations

import textwrap

import bpy

from ..core import native, settings, units
from . import properties, session


def _wrapped(layout, text: str, icon: str = "NONE", width: int = 48) -> None:
    lines = textwrap.wrap(text, width) or [""]
    column = layout.column(align=True)
    column.scale_y = 0.8
    for index, line in enumerate(lines):
        column.label(text=line, icon=icon if index == 0 else "BLANK1")


class _Panel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "lightopt"


class LIGHTOPT_PT_main(_Panel, bpy.types.Panel):
    bl_idname = "LIGHTOPT_PT_main"
    bl_label = "lightopt"

    def draw(self, context):
        layout = self.layout
        props = context.scene.lightopt
        problem = native.load_error()
        if problem or not properties.solver_registered():
            box = layout.box()
            _wrapped(box, problem or session.library_message(), icon="ERROR")
            box.operator("lightopt.retry_library", icon="FILE_REFRESH")

        box = layout.box()
        box.label(text="Target", icon="BRUSH_DATA")
        box.prop(props, "target_units", text="")
        box.prop(props, "target_strength", text=f"Strength ({units.UNIT_LABELS[props.target_units]})")
        if props.target_units == units.ILLUMINANCE:
            radiance = float(units.radiance_from_illuminance(props.target_strength, 1.0))
            box.label(text=f"= {radiance:.4g} W/(m² sr) times albedo")
        row = box.row(align=True)
        row.operator("lightopt.target_create", text="Create", icon="ADD")
        row.operator("lightopt.target_paint", text="Paint", icon="VPAINT_HLT")
        row.operator("lightopt.target_clear", text="Clear", icon="X")
        row = box.row(align=True)
        row.operator("lightopt.target_from_lighting", text="From Lighting", icon="LIGHT")
        row.operator("lightopt.weight_show", text="Weight", icon="WPAINT_HLT")

        box = layout.box()
        box.label(text="Lamps", icon="LIGHT_POINT")
        box.prop(props, "user_lamps")
        box.prop(props, "continue_previous")
        row = box.row(align=True)
        row.prop(props, "start_grid", text="Grid")
        row.prop(props, "start_power", text="W")
        box.prop(props, "lamp_radius")

        box = layout.box()
        box.label(text="Run", icon="PLAY")
        if session.job is not None:
            _wrapped(box, session.progress_text or "Starting...", icon="TIME")
            box.operator("lightopt.cancel", icon="CANCEL")
        else:
            row = box.row(align=True)
            row.operator("lightopt.find_candidates", icon="VIEWZOOM")
            row.operator("lightopt.optimize", icon="PLAY")
            box.operator("lightopt.export_job", icon="EXPORT")
        if props.result_text:
            _wrapped(box, props.result_text, icon="INFO")
        last = session.last_run
        for message in last.messages if last is not None else ():
            _wrapped(box, message, icon="ERROR")
        if last is not None:
            effects = box.column(align=True)
            effects.label(text="Effects simulated", icon="SHADING_RENDERED")
            for line in last.effects:
                _wrapped(effects, line)
        if last is not None and last.checkpoint_count > 1:
            row = box.row(align=True)
            shown = last.checkpoint if last.checkpoint >= 0 else last.checkpoint_count - 1
            row.label(text=f"Checkpoint {shown}/{last.checkpoint_count - 1}")
            for step, icon in (("FIRST", "REW"), ("PREVIOUS", "TRIA_LEFT"),
                               ("NEXT", "TRIA_RIGHT"), ("LAST", "FF")):
                row.operator("lightopt.checkpoint", text="", icon=icon).step = step

        box = layout.box()
        row = box.row()
        row.prop(props, "show_candidates", icon="FORWARD")
        if props.has_selected_candidate:
            row.label(text=f"Selected Δ {props.selected_delta:.4g}")


class LIGHTOPT_PT_settings(_Panel, bpy.types.Panel):
    bl_idname = "LIGHTOPT_PT_settings"
    bl_label = "Solver Settings"
    bl_parent_id = "LIGHTOPT_PT_main"

    @classmethod
    def poll(cls, context):
        return properties.solver_registered()

    def draw(self, context):
        group = context.scene.lightopt_solver
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        for name in settings.GROUPS:
            column = layout.column(heading=name, align=True)
            column.label(text=name)
            for option in group.bound:
                if option.spec.group == name:
                    column.prop(group, option.identifier)


class LIGHTOPT_PT_advanced(_Panel, bpy.types.Panel):
    bl_idname = "LIGHTOPT_PT_advanced"
    bl_label = "Advanced"
    bl_parent_id = "LIGHTOPT_PT_settings"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        group = context.scene.lightopt_solver
        layout = self.layout
        layout.label(text="Empty fields keep the library's default")
        for info in group.advanced:
            layout.prop(group, settings.property_identifier(info.name))


CLASSES = (LIGHTOPT_PT_main, LIGHTOPT_PT_settings, LIGHTOPT_PT_advanced)
