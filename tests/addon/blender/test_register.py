"""Enabling the add-on; a missing library."""
import json
import os
import shutil
import subprocess

import addon_utils
import bpy

from lightopt.blender import operators, panel, properties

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
    assert solver.bl_rna.properties["adam_step"].description.startswith("how far ADAM moves the lights")
    assert set(OPERATORS) >= {"lightopt.optimize", "lightopt.cancel", "lightopt.find_candidates"}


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
    result = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup",
                             "--python-exit-code", "1", "--addons", "lightopt",
                             "--python", str(tmp_path / "probe.py")],
                            env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    line = next(l for l in result.stdout.splitlines() if l.startswith("PROBE "))
    out = json.loads(line[len("PROBE "):])
    assert out["panel"] and out["operator"] and out["target"]
    assert not out["solver"]
    expected_path = str(scripts / "addons" / "lightopt" / "lib" / "liblightopt.so")
    assert "liblightopt.so not found" in out["message"] and expected_path in out["message"]
    assert "scripts/install-addon.sh" in out["message"]
    assert "liblightopt.so not found" in out["optimize"]
