"""Panel settings against the library's real typed option registry."""
import copy

import numpy as np
import pytest

from lightopt.core import settings


@pytest.fixture(scope="module")
def data(library):
    return library.options_json()


@pytest.fixture(scope="module")
def registry(data):
    return settings.registry_from(data)


def test_the_registry_follows_the_schema_and_holds_every_option(registry, library):
    # The same names, in the same order, as the library's own list.
    assert list(registry) == [name for name, _, _ in library.options_registry()]
    for option in registry.values():
        assert option.type in settings.TYPES and option.quantity in settings.QUANTITIES
        assert option.label and option.help and option.group
        assert (option.type == settings.CHOICE) == bool(option.choices)
        if option.min is not None and option.max is not None:
            assert option.min <= option.max


def test_every_option_but_up_has_a_place_in_the_panel(registry):
    shown, advanced = settings.panel_options(registry)
    assert [o.name for o in shown] == list(settings.PANEL_SHOWN)
    placed = {o.name for o in shown} | {o.name for g in advanced.values() for o in g} \
        | {settings.GRID_POWER}
    assert placed | set(settings.FIXED_OPTIONS) == set(registry)
    assert "up" not in placed
    for group, options in advanced.items():
        assert all(o.group == group for o in options)


def test_the_defaults_are_the_librarys(registry, context):
    defaults = context.options()
    for option in registry.values():
        assert settings.format_value(option, option.default_value) == defaults.get(option.name) \
            or option.type == settings.NUMBER


def test_every_choice_is_accepted_by_the_library(context, registry):
    for option in registry.values():
        for value, label in option.choices:
            assert label
            assert context.options({option.name: value}).get(option.name) == value


def test_a_bound_is_what_the_library_enforces(context, registry):
    for option in registry.values():
        if option.type == settings.INTEGER and option.max is not None:
            with pytest.raises(Exception, match=option.name):
                context.options({option.name: str(int(option.max) + 1)})
        if option.type in (settings.INTEGER, settings.NUMBER) and option.min is not None \
                and option.min > -1e300:
            with pytest.raises(Exception, match=option.name):
                context.options({option.name: settings.format_value(option, option.min - 1.0)})


def test_only_changed_values_are_sent_and_up_is_z(registry):
    untouched = {name: registry[name].default_value for name in settings.PANEL_SHOWN}
    # A float widget stores float32: its default must not count as a change.
    untouched["insert.threshold"] = float(np.float32(untouched["insert.threshold"]))
    assert settings.native_values(registry, untouched, (4, 5, 0)) == {
        "up": "z", "ies.interpolation": "cycles4"}
    changed = dict(untouched, **{"insert.threshold": float(np.float32(0.3)),
                                 "merge.enabled": False, "method": "lbfgs", "seed": "7"})
    assert settings.native_values(registry, changed, (4, 5, 0)) == {
        "up": "z", "ies.interpolation": "cycles4", "insert.threshold": "0.3", "merge.enabled": "false", "method": "lbfgs",
        "seed": "7"}


def test_the_seed_is_unsigned_64_bit_end_to_end(registry, context):
    largest = str(2 ** 64 - 1)
    values = settings.native_values(registry, {"seed": largest}, (4, 5, 0))
    assert values["seed"] == largest
    assert context.options(values).get("seed") == largest
    for bad in ("-1", str(2 ** 64), "1.5", "lots", ""):
        with pytest.raises(ValueError, match="is not a whole number from 0 to "
                           "18446744073709551615"):
            settings.native_values(registry, {"seed": bad}, (4, 5, 0))


def test_a_float32_value_reaches_the_library_as_the_number_typed(context, registry):
    values = settings.native_values(registry, {"adam.step": float(np.float32(0.2))}, (4, 5, 0))
    assert context.options(values).get("adam.step") == context.options(
        {"adam.step": "0.2"}).get("adam.step")


def test_ies_interpolation_is_the_running_blenders_cycles(registry, context):
    for version, expected in (((3, 4, 1), "cycles3"), ((3, 6, 0), "cycles3"), ((4, 0, 0), "cycles4"),
                              ((4, 5, 17), "cycles4"), ((5, 0, 1), "cycles5"), ((6, 1, 0), "cycles5")):
        values = settings.native_values(registry, {}, version)
        assert values["ies.interpolation"] == expected, version
        assert context.options(values).get("ies.interpolation") == expected
    with pytest.raises(ValueError, match="option ies.interpolation is set by the add-on"):
        settings.native_values(registry, {"ies.interpolation": "cycles3"}, (4, 5, 0))


def test_the_add_on_refuses_to_set_up_or_unknown_options(registry):
    with pytest.raises(ValueError, match="option up is set by the add-on"):
        settings.native_values(registry, {"up": "y"}, (4, 5, 0))
    with pytest.raises(ValueError, match="unknown option 'nope'"):
        settings.native_values(registry, {"nope": 1}, (4, 5, 0))


def test_a_library_without_a_panel_option_is_a_clear_mismatch(data):
    smaller = {"options": [o for o in data["options"] if o["name"] != "method"]}
    with pytest.raises(ValueError, match="no option method"):
        settings.registry_from(smaller)


def test_an_entry_off_the_schema_is_a_clear_mismatch(data):
    changed = copy.deepcopy(data)
    seed = next(o for o in changed["options"] if o["name"] == "seed")
    seed["default"] = "one"
    with pytest.raises(ValueError, match="option seed: 'one' is not a seed"):
        settings.registry_from(changed)
    del seed["label"]
    with pytest.raises(ValueError, match="lacks 'label'"):
        settings.registry_from(changed)
    seed["label"], seed["default"], seed["type"] = "Seed", "1", "u64"
    with pytest.raises(ValueError, match="unknown type 'u64'"):
        settings.registry_from(changed)


def test_the_json_size_query_is_exact(library):
    import ctypes
    needed = ctypes.c_size_t()
    assert library.lo_options_json(None, 0, ctypes.byref(needed)) == 0
    small = ctypes.create_string_buffer(needed.value - 1)
    assert library.lo_options_json(small, len(small), ctypes.byref(needed)) != 0


def test_a_tooltip_gives_the_help_and_the_default_with_its_unit():
    power = settings.Option("grid.power", "number", "0.5", 0.0, None, "W", "power", (),
                            "Method", "Grid Power", "power of each light of a starting grid")
    assert power.description == ("power of each light of a starting grid (default 0.5 W; "
                                 "option grid.power)")
    seed = settings.Option("seed", "seed", "1", None, None, "", "none", (), "Method", "Seed",
                           "same seed, same lights")
    assert seed.description == "same seed, same lights (default 1; option seed)"


def test_the_task_presets_are_en_12464_1s_values(data):
    presets = {p.id: p for p in settings.task_presets_from(data)}
    # EN 12464-1:2011, offices: writing, typing, reading 500 lx and U0 0.60;
    # circulation areas and corridors 100 lx and 0.40.
    assert (presets["office.writing"].illuminance, presets["office.writing"].uniformity) == (500.0, 0.60)
    assert (presets["traffic.corridor"].illuminance, presets["traffic.corridor"].uniformity) == (100.0, 0.40)
    assert (presets["library.reading"].illuminance, presets["hotel.kitchen"].illuminance) == (500.0, 500.0)
    assert len(presets) == len(data["task_presets"])  # ids are unique
    for preset in presets.values():
        assert preset.illuminance > 0 and 0 < preset.uniformity <= 1 and preset.label
        assert f"{preset.illuminance:.0f} lx" in preset.title
