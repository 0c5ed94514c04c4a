"""Panel settings <-> the library's named options.

The library's registry (lo_option_count / lo_option_describe) is the one
source of every option's name, default and help text; this module adds only
what a panel needs and the registry cannot say: which options the panel shows
as typed widgets, their kind and labels. Defaults are never written here.
Every other option of the registry appears under "Advanced" as text, so the
panel reaches them all.

Values go back as text, and only where they differ from the default: a float
widget holds a float32, and sending its value back unasked would move a
default such as 4 pi by a rounding step.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FLOAT, INT, BOOL, ENUM, TEXT = "FLOAT", "INT", "BOOL", "ENUM", "TEXT"

# Set by the add-on itself, never by the panel: Blender is z-up.
FIXED_OPTIONS = {"up": "z"}


@dataclass(frozen=True)
class PanelOption:
    name: str  # the native option name
    kind: str
    label: str
    items: tuple[tuple[str, str], ...] = ()  # ENUM: (native value, label)
    group: str = "Settings"
    soft_max: float | None = None


_AUTO_ON_OFF = (("auto", "Auto"), ("on", "On"), ("off", "Off"))

PANEL_OPTIONS = (
    PanelOption("method", ENUM, "Method", (("dynamic", "ADAM Dynamic"), ("adam", "ADAM"),
                                           ("lbfgs", "L-BFGS")), group="Method"),
    PanelOption("seed", INT, "Seed", group="Method"),
    PanelOption("dynamic.iterations", INT, "Effective Iterations", group="Method"),
    PanelOption("iterations", INT, "Iterations (ADAM, L-BFGS)", group="Method"),
    PanelOption("max_lights", INT, "Max Lights", group="Method"),
    PanelOption("adam.step", FLOAT, "ADAM Step Size", group="Optimiser", soft_max=2.0),
    PanelOption("adam.iterations", INT, "ADAM Iterations", group="Optimiser"),
    PanelOption("lbfgs.step", FLOAT, "L-BFGS Step Size", group="Optimiser", soft_max=2.0),
    PanelOption("lbfgs.iterations", INT, "L-BFGS Iterations", group="Optimiser"),
    PanelOption("insert.threshold", FLOAT, "Insertion Threshold", group="Insertion",
                soft_max=10.0),
    PanelOption("insert.power", FLOAT, "Inserted Power (W)", group="Insertion", soft_max=1000.0),
    PanelOption("candidates.selection", ENUM, "Selection", (("roulette", "Roulette Wheel"),
                                                            ("best", "Largest Delta")),
                group="Insertion"),
    PanelOption("candidates.shown", INT, "Arrows Shown", group="Insertion"),
    PanelOption("merge.enabled", BOOL, "Merge Dim Lights", group="Clean-up"),
    PanelOption("merge.threshold", FLOAT, "Dim Below (W)", group="Clean-up", soft_max=1000.0),
    PanelOption("merge.range", FLOAT, "Merge Range (m)", group="Clean-up", soft_max=100.0),
    PanelOption("penalty.height", FLOAT, "Height Penalty", group="Penalties", soft_max=1.0),
    PanelOption("penalty.power", FLOAT, "Power Penalty", group="Penalties", soft_max=1.0),
    # What the effects plan decides (auto), or forced on or off.
    PanelOption("color", ENUM, "Colour", _AUTO_ON_OFF, group="Effects"),
    PanelOption("shadows", ENUM, "Shadows", _AUTO_ON_OFF, group="Effects"),
    PanelOption("indirect", ENUM, "Indirect Light", _AUTO_ON_OFF, group="Effects"),
    PanelOption("indirect.bounces", INT, "Most Bounces", group="Effects"),
    PanelOption("effects.tolerance", FLOAT, "Tolerance", group="Effects", soft_max=0.1),
)
GROUPS = ("Method", "Optimiser", "Insertion", "Clean-up", "Penalties", "Effects")


@dataclass(frozen=True)
class OptionInfo:
    name: str
    default: str
    help: str


@dataclass(frozen=True)
class BoundOption:
    """A panel option with the registry's default and help attached."""
    spec: PanelOption
    info: OptionInfo

    @property
    def identifier(self) -> str:
        """A Blender property name: dots are not allowed."""
        return property_identifier(self.spec.name)

    @property
    def default(self):
        return parse_value(self.spec.kind, self.info.default, self.spec.name)


def property_identifier(name: str) -> str:
    return name.replace(".", "_")


def parse_value(kind: str, text: str, name: str = "?"):
    """A registry default as the Python value of the panel widget."""
    try:
        if kind == FLOAT:
            return float(text)
        if kind == INT:
            return int(text)
        if kind == BOOL:
            return {"true": True, "false": False}[text]
    except (KeyError, ValueError) as error:
        raise ValueError(f"option {name}: default {text!r} is not a {kind.lower()}") from error
    return text  # ENUM, TEXT


def format_value(kind: str, value) -> str:
    """A widget value as the text the library parses."""
    if kind == FLOAT:
        # The shortest text that reads back as the same float32: the number
        # the user typed, not its float32 rounding error.
        return np.format_float_positional(np.float32(value), unique=True, trim="-")
    if kind == INT:
        return str(int(value))
    if kind == BOOL:
        return "true" if value else "false"
    return str(value)


def _same(kind: str, value, default_text: str) -> bool:
    if kind == FLOAT:
        return np.float32(value) == np.float32(float(default_text))
    return format_value(kind, value) == format_value(kind, parse_value(kind, default_text))


def registry_from(entries) -> dict[str, OptionInfo]:
    """OptionInfo by name from native.Library.options_registry()."""
    return {name: OptionInfo(name, default, help_text) for name, default, help_text in entries}


def bind(registry: dict[str, OptionInfo]) -> tuple[list[BoundOption], list[OptionInfo]]:
    """The panel's typed options and the rest (shown as text), both with the
    registry's defaults. Raises ValueError when the panel names an option the
    library does not have, or a default does not fit the widget."""
    missing = [spec.name for spec in PANEL_OPTIONS if spec.name not in registry]
    if missing:
        raise ValueError(f"the library has no option {', '.join(missing)}; "
                         "the add-on and liblightopt do not match")
    bound = [BoundOption(spec, registry[spec.name]) for spec in PANEL_OPTIONS]
    for option in bound:
        option.default  # raises when the widget kind cannot hold the default
        if option.spec.kind == ENUM and option.info.default not in dict(option.spec.items):
            raise ValueError(f"option {option.spec.name}: default {option.info.default!r} is "
                             "not among the panel's choices")
    typed = {spec.name for spec in PANEL_OPTIONS} | set(FIXED_OPTIONS)
    advanced = [info for name, info in registry.items() if name not in typed]
    return bound, advanced


def native_values(registry: dict[str, OptionInfo], values: dict[str, object]) -> dict[str, str]:
    """The options to set: the fixed ones plus every panel value (keyed by
    native name) that differs from its default. Advanced values are text;
    an empty text means the default."""
    kinds = {spec.name: spec.kind for spec in PANEL_OPTIONS}
    out = dict(FIXED_OPTIONS)
    for name, value in values.items():
        if name in FIXED_OPTIONS:
            raise ValueError(f"option {name} is set by the add-on ({FIXED_OPTIONS[name]})")
        if name not in registry:
            raise ValueError(f"unknown option {name!r}")
        kind = kinds.get(name, TEXT)
        if kind == TEXT and str(value).strip() == "":
            continue
        text = str(value).strip() if kind == TEXT else value
        if not _same(kind, text, registry[name].default):
            out[name] = format_value(kind, text)
    return out
