"""Enabling the add-on; a missing library."""
import json
import os
import shutil

import addon_utils
import bpy
import pytest
from launch import run_blender

from lightopt.blender import operators, panel, properties, session

OPERATORS = [cls.bl_idname for cls in operators.CLASSES]


def test_enabling_registers_the_panel_operators_and_settings():
    main = bpy.types.LIGHTOPT_PT_main
    assert (main.bl_space_type, main.bl_region_type, main.bl_category) == ("VIEW_3D", "UI",
                                                                           "lightopt")
    for cls in panel.CLASSES:
        assert hasattr(bpy.types, cls.__name__)
    for idname in OPERATORS:
        group, name = idname.split(".")
        assert hasattr(getattr(bpy.ops, group), name), idname
        assert getattr(getattr(bpy.ops, group), name).get_rna_type().name
    solver = bpy.context.scene.lightopt_solver
    assert solver.method == "dynamic"
    assert abs(solver.adam_step - 0.15) < 1e-7  # the library's default, as float32
    # Every widget is typed from the registry: tooltip, ranges, choices, the seed as text.
    registry = session.registry()
    assert solver.bl_rna.properties["adam_step"].description.startswith(
        registry["adam.step"].help)
    memory = solver.bl_rna.properties["lbfgs_memory"]
    assert (memory.type, memory.hard_min, memory.hard_max) == (
        "INT", registry["lbfgs.memory"].min, registry["lbfgs.memory"].max)
    assert [i.identifier for i in solver.bl_rna.properties["method"].enum_items] == [
        value for value, _ in registry["method"].choices]
    for option in registry.values():  # lengths in the scene's unit, powers in W
        if option.type == "number" and option.quantity in ("length", "power"):
            assert solver.bl_rna.properties[option.identifier].unit == option.quantity.upper()
    assert solver.seed == "1"


def test_a_radiance_setting_is_entered_in_lux():
    """Whichever options the library measures as radiance: here insert.threshold
    made one, on a group of its own."""
    import dataclasses
    import math
    registry = dict(session.registry())
    option = dataclasses.replace(registry["insert.threshold"], quantity="radiance")
    registry[option.name] = option
    cls = properties.make_solver_group(registry)
    bpy.utils.register_class(cls)
    bpy.types.WindowManager.lightopt_lux_check = bpy.props.PointerProperty(type=cls)
    try:
        group = bpy.context.window_manager.lightopt_lux_check
        setattr(group, properties.lux_identifier(option), 683.0 * math.pi * 0.02)
        assert abs(getattr(group, option.identifier) - 0.02) < 1e-6  # L = E / (683 pi), white
        assert abs(getattr(group, properties.lux_identifier(option)) - 42.91) < 0.01
    finally:
        del bpy.types.WindowManager.lightopt_lux_check
        bpy.utils.unregister_class(cls)


def test_disabling_unregisters_everything():
    addon_utils.disable("lightopt", default_set=True)
    try:
        assert not hasattr(bpy.types, "LIGHTOPT_PT_main")
        assert not hasattr(bpy.types.Scene, "lightopt")
        assert not hasattr(bpy.types.Scene, "lightopt_solver")
        assert not properties.solver_registered()
    finally:
        addon_utils.enable("lightopt", default_set=True, handle_error=None)
    assert hasattr(bpy.types.Scene, "lightopt_solver")


PROBE = r"""
import bpy, json
from lightopt.blender import properties, session
out = {"panel": hasattr(bpy.types, "LIGHTOPT_PT_main"),
       "operator": hasattr(bpy.types, "LIGHTOPT_OT_optimize"),
       "solver": properties.solver_registered(),
       "message": session.library_message()}
bpy.ops.mesh.primitive_plane_add()
bpy.ops.lightopt.target_create()
out["target"] = bpy.context.object.data.color_attributes.get("lightopt_target") is not None
try:
    bpy.ops.lightopt.optimize()
    out["optimize"] = "ran"
except RuntimeError as error:
    out["optimize"] = str(error)
print("PROBE " + json.dumps(out))
"""


def test_a_missing_library_leaves_a_working_add_on_that_says_how_to_fix_it(repo, tmp_path):
    # The add-on installed as a user would have it, but without lib/ and
    # outside the checkout, so that no liblightopt.so can be found.
    scripts = tmp_path / "scripts"
    shutil.copytree(repo / "addon" / "lightopt", scripts / "addons" / "lightopt",
                    ignore=shutil.ignore_patterns("lib", "__pycache__"))
    (tmp_path / "probe.py").write_text(PROBE)
    env = {k: v for k, v in os.environ.items() if k != "LIGHTOPT_LIBRARY"}
    env["BLENDER_USER_SCRIPTS"] = str(scripts)
    result = run_blender(tmp_path / "probe.py", addons=["lightopt"], env=env)
    assert result.returncode == 0, result.stdout + result.stderr
    line = next(l for l in result.stdout.splitlines() if l.startswith("PROBE "))
    out = json.loads(line[len("PROBE "):])
    assert out["panel"] and out["operator"] and out["target"]
    assert not out["solver"]
    from lightopt.core.native import LIBRARY_NAME
    expected_path = str(scripts / "addons" / "lightopt" / "lib" / LIBRARY_NAME)
    assert f"{LIBRARY_NAME} not found" in out["message"] and expected_path in out["message"]
    assert "scripts/install-addon.sh" in out["message"]
    assert f"{LIBRARY_NAME} not found" in out["optimize"]


def test_the_preferences_name_the_library_and_a_named_library_that_fails_is_an_error(
        monkeypatch, tmp_path):
    from lightopt.blender import preferences
    from lightopt.core import native

    good = native.load().path
    prefs = bpy.context.preferences.addons[preferences.ADDON].preferences
    monkeypatch.delenv(native.ENV_LIBRARY, raising=False)
    try:
        missing = tmp_path / "missing" / native.LIBRARY_NAME
        prefs.library_path = str(missing)
        message = native.load_error()
        assert message.startswith(f"the add-on preferences' Library Path names {missing}, "
                                  "which does not exist (no other copy is tried)")
        bogus = tmp_path / native.LIBRARY_NAME
        bogus.write_text("not a shared object")
        prefs.library_path = str(bogus)
        assert native.load_error().startswith(f"cannot load {bogus}")
        prefs.library_path = str(good)
        assert native.load_error() is None and native.load().path == good
        # The environment variable wins over the preferences, even when it
        # names a file that is not there.
        monkeypatch.setenv(native.ENV_LIBRARY, str(missing))
        with pytest.raises(native.LibraryNotFound) as error:
            native.load(reload=True)
        assert str(error.value).startswith(f"the environment variable {native.ENV_LIBRARY} "
                                           f"names {missing}, which does not exist")
    finally:
        monkeypatch.undo()
        prefs.library_path = ""
        native.load(reload=True)
