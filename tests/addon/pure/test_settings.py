"""Panel settings against the library's real option registry."""
import numpy as np
import pytest

from lightopt.core import settings


@pytest.fixture(scope="module")
def registry(library):
    return settings.registry_from(library.options_registry())


def test_every_panel_option_exists_with_a_default_its_widget_can_hold(registry):
    bound, advanced = settings.bind(registry)
    assert [b.spec.name for b in bound] == [s.name for s in settings.PANEL_OPTIONS]
    for option in bound:
        assert option.default == settings.parse_value(option.spec.kind, option.info.default)
        assert option.info.help
    # Every other registry option is reachable as text, except the ones the
    # add-on sets itself.
    shown = {b.spec.name for b in bound} | {a.name for a in advanced}
    assert shown | set(settings.FIXED_OPTIONS) == set(registry)
    assert "up" not in shown


def test_the_defaults_are_the_thesis_values(registry):
    bound = {b.spec.name: b.default for b in settings.bind(registry)[0]}
    assert bound["method"] == "dynamic"
    assert bound["adam.step"] == pytest.approx(0.15) and bound["insert.threshold"] == 0.15
    assert bound["adam.iterations"] == 80 and bound["lbfgs.iterations"] == 5


def test_every_choice_of_the_panel_is_accepted_by_the_library(context):
    for spec in settings.PANEL_OPTIONS:
        for value, _label in spec.items:
            options = context.options({spec.name: value})
            assert options.get(spec.name) == value


def test_only_changed_values_are_sent_and_up_is_z(registry):
    bound = settings.bind(registry)[0]
    untouched = {b.spec.name: b.default for b in bound}
    # A float widget stores float32: its default must not count as a change.
    untouched["adam.step"] = float(np.float32(untouched["adam.step"]))
    assert settings.native_values(registry, untouched) == {"up": "z"}
    changed = dict(untouched, **{"adam.step": float(np.float32(0.3)), "merge.enabled": False,
                                 "method": "lbfgs", "seed": 7})
    assert settings.native_values(registry, changed) == {
        "up": "z", "adam.step": "0.3", "merge.enabled": "false", "method": "lbfgs", "seed": "7"}


def test_a_float32_value_reaches_the_library_as_the_number_typed(context, registry):
    values = settings.native_values(registry, {"adam.step": float(np.float32(0.2))})
    assert context.options(values).get("adam.step") == context.options(
        {"adam.step": "0.2"}).get("adam.step")


def test_advanced_text_is_sent_verbatim_and_empty_means_default(registry, context):
    values = settings.native_values(registry, {"lbfgs.memory": " 6 ", "adam.beta1": ""})
    assert values == {"up": "z", "lbfgs.memory": "6"}
    bad = settings.native_values(registry, {"lbfgs.memory": "many"})
    with pytest.raises(Exception, match="lbfgs.memory: 'many' is not an integer"):
        context.options(bad)


def test_the_add_on_refuses_to_set_up_or_unknown_options(registry):
    with pytest.raises(ValueError, match="option up is set by the add-on"):
        settings.native_values(registry, {"up": "y"})
    with pytest.raises(ValueError, match="unknown option 'nope'"):
        settings.native_values(registry, {"nope": 1})


def test_a_library_without_a_panel_option_is_a_clear_mismatch(registry):
    smaller = {k: v for k, v in registry.items() if k != "merge.range"}
    with pytest.raises(ValueError, match="no option merge.range"):
        settings.bind(smaller)


def test_a_default_that_does_not_fit_its_widget_is_a_clear_mismatch(registry):
    changed = dict(registry, seed=settings.OptionInfo("seed", "one", "?"))
    with pytest.raises(ValueError, match="option seed: default 'one' is not a int"):
        settings.bind(changed)
