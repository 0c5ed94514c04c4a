"""The add-on's properties, saved with the .blend file.

Scene.lightopt: targets, lamps and overlay (always registered).
Scene.lightopt_solver: the solver settings, made at registration from the
library's option registry (names, defaults, help), so it exists only when
the library loads; the panel says why when it does not.
"""

import bpy
from bpy.props import (BoolProperty, EnumProperty, FloatProperty, IntProperty, IntVectorProperty,
                       PointerProperty, StringProperty)

from ..core import settings, units


def _show_candidates_changed(self, context):
    from . import overlay
    overlay.set_visible(context.scene, self.show_candidates)


class LIGHTOPT_PG_scene(bpy.types.PropertyGroup):
    target_units: EnumProperty(
        name="Units", default=units.RADIANCE,
        items=[(units.RADIANCE, "Radiance", "W/(m² sr): what a camera (Cycles) sees of the "
                "surface"),
               (units.ILLUMINANCE, "Illuminance (lux)", "Light arriving at the surface, "
                "for lighting designers: L = albedo * lux / (683 pi)")])
    target_strength: FloatProperty(
        name="Target Strength", default=1.0, min=0.0, soft_max=1000.0,
        description="The painted target colour times this is the target, in the units chosen")
    user_lamps: EnumProperty(
        name="Your Lamps", default="FIXED",
        items=[("FIXED", "Keep Fixed", "Point lamps you placed light the scene but do not "
                "change"),
               ("OPTIMISE", "Optimise", "Point lamps you placed are starting lights: moved "
                "and re-powered, never removed")])
    continue_previous: BoolProperty(
        name="Start From Last Result", default=False,
        description="Start from the lamps lightopt made before (ADAM and L-BFGS need starting "
        "lights); otherwise they are replaced from scratch")
    start_grid: IntVectorProperty(
        name="Starting Grid", size=2, default=(0, 0), min=0, soft_max=10,
        description="Start with nx x ny lamps over the scene, three quarters of the way up "
        "(the thesis's start for ADAM and L-BFGS); 0 x 0 for none")
    start_power: FloatProperty(
        name="Grid Power (W)", default=10.0, min=0.0, soft_max=1000.0,
        description="Power of each lamp of the starting grid")
    lamp_radius: FloatProperty(
        name="Lamp Radius", default=0.05, min=0.0, soft_max=1.0, unit="LENGTH",
        description="Radius of the lamps lightopt makes (softens shadows only)")
    show_candidates: BoolProperty(
        name="Show Candidates", default=True, update=_show_candidates_changed,
        description="Show the light-candidate arrows and the selected delta")
    has_selected_candidate: BoolProperty(default=False, options={"HIDDEN"})
    selected_delta: FloatProperty(name="Selected Delta", default=0.0, options={"HIDDEN"},
                                  description="Weighted radiance difference of the selected "
                                  "candidate")
    result_text: StringProperty(name="Result", default="", options={"HIDDEN"})


def _property(option: settings.BoundOption):
    spec, info = option.spec, option.info
    common = dict(name=spec.label, description=f"{info.help} ({info.name}, default "
                  f"{info.default})", default=option.default)
    if spec.kind == settings.FLOAT:
        extra = {"soft_max": spec.soft_max} if spec.soft_max is not None else {}
        return FloatProperty(min=0.0, precision=4, **common, **extra)
    if spec.kind == settings.INT:
        return IntProperty(min=0, **common)
    if spec.kind == settings.BOOL:
        return BoolProperty(**common)
    return EnumProperty(items=[(value, label, "") for value, label in spec.items], **common)


def make_solver_group(registry: dict[str, settings.OptionInfo]):
    """A PropertyGroup class with one property per panel option and one text
    property per other option (empty = the library's default)."""
    bound, advanced = settings.bind(registry)
    annotations = {option.identifier: _property(option) for option in bound}
    for info in advanced:
        annotations[settings.property_identifier(info.name)] = StringProperty(
            name=info.name, default="", description=f"{info.help} (empty: {info.default})")
    cls = type("LIGHTOPT_PG_solver", (bpy.types.PropertyGroup,), {
        "__annotations__": annotations,
        "bound": bound,
        "advanced": advanced,
    })
    return cls


def solver_values(group) -> dict[str, object]:
    """The panel's solver settings by native option name."""
    values = {o.spec.name: getattr(group, o.identifier) for o in group.bound}
    for info in group.advanced:
        values[info.name] = getattr(group, settings.property_identifier(info.name))
    return values


_solver_class = None


def register_solver(registry) -> None:
    global _solver_class
    if _solver_class is not None:
        return
    cls = make_solver_group(registry)
    bpy.utils.register_class(cls)
    bpy.types.Scene.lightopt_solver = PointerProperty(type=cls)
    _solver_class = cls


def solver_registered() -> bool:
    return _solver_class is not None


def register() -> None:
    bpy.utils.register_class(LIGHTOPT_PG_scene)
    bpy.types.Scene.lightopt = PointerProperty(type=LIGHTOPT_PG_scene)


def unregister() -> None:
    global _solver_class
    if _solver_class is not None:
        del bpy.types.Scene.lightopt_solver
        bpy.utils.unregister_class(_solver_class)
        _solver_class = None
    del bpy.types.Scene.lightopt
    bpy.utils.unregister_class(LIGHTOPT_PG_scene)
