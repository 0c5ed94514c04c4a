"""Panel settings <-> the library's typed option registry.

The library's registry (lo_options_json) is the one source of every option's
name, type, default, range, unit, quantity, choices, group, label and help:
nothing of it is repeated here. This module only reads it, turns widget
values into the text the library parses, and says which few options the
panel shows first (the rest sit under "Advanced", in their groups).

Values go back as text, and only where they differ from the default: a float
widget holds a float32, and sending its value back unasked would move a
default such as 4 pi by a rounding step.

The seed is an unsigned 64-bit integer end to end. Blender's IntProperty is
a signed 32-bit int and a FloatProperty a float32, so neither can hold it;
the panel keeps it as decimal text (exact, every value reachable, and what
the library parses), checked here before it is sent.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

NUMBER, INTEGER, BOOL, CHOICE, SEED = "number", "integer", "bool", "choice", "seed"
TYPES = (NUMBER, INTEGER, BOOL, CHOICE, SEED)
QUANTITIES = ("power", "length", "radiance", "fraction", "count", "none")
SEED_MAX = 2 ** 64 - 1

# Set by the add-on itself, never by the panel (fixed_values): Blender is
# z-up, and lightopt looks IES profiles up as the running Blender's Cycles
# does (Cycles 4.0 changed how; native/src/radiance/lights/ies.h).
IES_INTERPOLATION = "ies.interpolation"
FIXED_OPTIONS = {"up": "z", IES_INTERPOLATION: "the running Blender's Cycles"}

# The light types ADAM Dynamic may insert (issue 14); its choices are the
# registry's.
LIGHT_TYPES = "light.types"

# The power of the starting grid's lamps, shown beside the grid in the Lamps
# box rather than among the solver settings.
GRID_POWER = "grid.power"

# The options the panel shows first, in this order; every other one is under
# "Advanced", grouped by the registry's group, but for GRID_POWER.
PANEL_SHOWN = ("method", "seed", LIGHT_TYPES, "dynamic.iterations", "iterations", "max_lights",
               "insert.threshold", "candidates.selection", "merge.enabled", "color", "shadows",
               "indirect", "targets.spacing", "uniformity.goal")


@dataclass(frozen=True)
class Option:
    """One entry of lo_options_json."""
    name: str
    type: str
    default: str  # text, as the library prints it
    min: float | None
    max: float | None
    unit: str
    quantity: str
    choices: tuple[tuple[str, str], ...]  # (value, label)
    group: str
    label: str
    help: str

    @property
    def identifier(self) -> str:
        """A Blender property name: dots are not allowed."""
        return property_identifier(self.name)

    @property
    def default_value(self):
        return parse_value(self, self.default)

    @property
    def description(self) -> str:
        """The tooltip: the help in plain words, the default with its unit."""
        unit = f" {self.unit}" if self.unit else ""
        return f"{self.help} (default {self.default}{unit}; option {self.name})"


def property_identifier(name: str) -> str:
    return name.replace(".", "_")


def _option(entry: dict) -> Option:
    try:
        option = Option(entry["name"], entry["type"], entry["default"], entry["min"],
                        entry["max"], entry["unit"], entry["quantity"],
                        tuple((c["value"], c["label"]) for c in entry["choices"]),
                        entry["group"], entry["label"], entry["help"])
    except (KeyError, TypeError) as error:
        raise ValueError(f"the library's option {entry.get('name', '?')!r} lacks {error}; "
                         "the add-on and liblightopt do not match") from error
    if option.type not in TYPES or option.quantity not in QUANTITIES:
        raise ValueError(f"option {option.name}: unknown type {option.type!r} or quantity "
                         f"{option.quantity!r}; the add-on and liblightopt do not match")
    option.default_value  # raises when the default does not fit its type
    return option


def registry_from(data: dict) -> dict[str, Option]:
    """Option by name, in the library's order, from native.Library.options_json().
    Raises ValueError when an entry does not follow the schema or an option
    the panel shows is missing."""
    registry = {o.name: o for o in map(_option, data["options"])}
    missing = [name for name in PANEL_SHOWN + (GRID_POWER,) + tuple(FIXED_OPTIONS)
               if name not in registry]
    if missing:
        raise ValueError(f"the library has no option {', '.join(missing)}; "
                         "the add-on and liblightopt do not match")
    return registry


@dataclass(frozen=True)
class TaskPreset:
    """A task area of EN 12464-1 with its maintained illuminance (lx) and
    uniformity U0, as the library lists them (task_presets.h)."""
    id: str
    label: str
    illuminance: float
    uniformity: float

    @property
    def title(self) -> str:
        return f"{self.label}: {self.illuminance:.0f} lx, U0 {self.uniformity:.2f}"


def task_presets_from(data: dict) -> list[TaskPreset]:
    """The task presets of native.Library.options_json(), in its order."""
    return [TaskPreset(p["id"], p["label"], float(p["illuminance"]), float(p["uniformity"]))
            for p in data["task_presets"]]


def panel_options(registry: dict[str, Option]) -> tuple[list[Option], dict[str, list[Option]]]:
    """The options shown first (PANEL_SHOWN order) and the others by group
    (the registry's order), without GRID_POWER and the ones the add-on sets
    itself."""
    shown = [registry[name] for name in PANEL_SHOWN]
    advanced: dict[str, list[Option]] = {}
    for option in registry.values():
        if option.name not in PANEL_SHOWN + (GRID_POWER,) and option.name not in FIXED_OPTIONS:
            advanced.setdefault(option.group, []).append(option)
    return shown, advanced


def parse_seed(text) -> int:
    text = str(text).strip()
    if not text.isdigit() or int(text) > SEED_MAX:
        raise ValueError(f"seed {text!r} is not a whole number from 0 to {SEED_MAX}")
    return int(text)


def parse_value(option: Option, text: str):
    """A registry text as the Python value of the option's widget."""
    try:
        if option.type == NUMBER:
            return float(text)
        if option.type == INTEGER:
            return int(text)
        if option.type == BOOL:
            return {"true": True, "false": False}[text]
        if option.type == SEED:
            return parse_seed(text)
    except (KeyError, ValueError) as error:
        raise ValueError(f"option {option.name}: {text!r} is not a {option.type}") from error
    if text not in dict(option.choices):
        raise ValueError(f"option {option.name}: {text!r} is not one of "
                         f"{', '.join(v for v, _ in option.choices)}")
    return text


def format_value(option: Option, value) -> str:
    """A widget value as the text the library parses."""
    if option.type == NUMBER:
        # The shortest text that reads back as the same float32: the number
        # the user typed, not its float32 rounding error.
        return np.format_float_positional(np.float32(value), unique=True, trim="-")
    if option.type == INTEGER:
        return str(int(value))
    if option.type == BOOL:
        return "true" if value else "false"
    if option.type == SEED:
        return str(parse_seed(value))
    return str(value)


def _same(option: Option, value) -> bool:
    if option.type == NUMBER:
        return np.float32(value) == np.float32(float(option.default))
    return format_value(option, value) == format_value(option, option.default_value)


def ies_interpolation(registry: dict[str, Option], blender_version) -> str:
    """The registry's IES interpolation of the Cycles in that Blender
    (bpy.app.version): its choice cyclesN of the highest N up to Blender's
    major version."""
    majors = {int(value.removeprefix("cycles")): value
              for value, _ in registry[IES_INTERPOLATION].choices}
    return majors[max(major for major in majors if major <= blender_version[0])]


def fixed_values(registry: dict[str, Option], blender_version) -> dict[str, str]:
    """The values of FIXED_OPTIONS in that Blender (bpy.app.version)."""
    return {"up": "z", IES_INTERPOLATION: ies_interpolation(registry, blender_version)}


def native_values(registry: dict[str, Option], values: dict[str, object],
                  blender_version) -> dict[str, str]:
    """The options to set: the fixed ones (for that Blender) plus every
    widget value (keyed by native name) that differs from its default."""
    out = fixed_values(registry, blender_version)
    for name, value in values.items():
        if name in FIXED_OPTIONS:
            raise ValueError(f"option {name} is set by the add-on ({FIXED_OPTIONS[name]})")
        if name not in registry:
            raise ValueError(f"unknown option {name!r}")
        option = registry[name]
        if not _same(option, value):
            out[name] = format_value(option, value)
    return out
