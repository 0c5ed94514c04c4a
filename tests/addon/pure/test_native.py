"""The ctypes bridge against the real liblightopt."""
import ctypes
import json
import math
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from scenes import box_room, plane

from lightopt.core import native, packing, platforms

REPO = Path(__file__).resolve().parents[3]


def _abi_layout_program() -> Path:
    explicit = os.environ.get("LIGHTOPT_ABI_LAYOUT")
    path = Path(explicit) if explicit else REPO / "build" / "tests" / "abi_layout"
    if not path.is_file():
        pytest.skip("abi_layout is not built (ctest sets LIGHTOPT_ABI_LAYOUT)")
    return path


def test_struct_layouts_match_what_a_c_compiler_makes_of_the_header():
    layout = json.loads(subprocess.run([str(_abi_layout_program())], check=True,
                                       capture_output=True, text=True).stdout)
    mirrors = {"lo_spot": native.LoSpot, "lo_area": native.LoArea, "lo_light": native.LoLight, "lo_evaluation": native.LoEvaluation,
               "lo_candidate": native.LoCandidate, "lo_log_row": native.LoLogRow,
               "lo_progress": native.LoProgress, "lo_run_summary": native.LoRunSummary}
    assert set(layout) == set(mirrors)
    for name, struct in mirrors.items():
        assert ctypes.sizeof(struct) == layout[name]["size"], name
        offsets = {field: getattr(struct, field).offset for field, _ in struct._fields_}
        assert offsets == layout[name]["fields"], name


def test_every_function_of_the_header_is_declared():
    header = (REPO / "native" / "include" / "lightopt.h").read_text()
    declared = set(re.findall(r"LO_API[^;(]*?\b(lo_\w+)\s*\(", header))
    assert declared == set(native._FUNCTIONS)


def test_the_library_is_looked_up_in_the_documented_order(monkeypatch, tmp_path):
    addon = native.addon_directory()
    monkeypatch.delenv(native.ENV_LIBRARY, raising=False)
    monkeypatch.setattr(native, "configured_path", "")
    assert native.candidate_paths() == [addon / "lib" / native.LIBRARY_NAME,
                                        addon.parent.parent / "build" / "native" / native.LIBRARY_NAME]
    # A named library is the only one tried: the preferences' path, and the
    # environment variable over it.
    monkeypatch.setattr(native, "configured_path", str(tmp_path / "preferred.so"))
    assert native.candidate_paths() == [tmp_path / "preferred.so"]
    monkeypatch.setenv(native.ENV_LIBRARY, str(tmp_path / "explicit.so"))
    assert native.candidate_paths() == [tmp_path / "explicit.so"]


def test_a_named_library_that_is_missing_is_an_error_not_a_fallback(monkeypatch, tmp_path,
                                                                    restore_library):
    missing = tmp_path / "nowhere" / native.LIBRARY_NAME
    monkeypatch.setenv(native.ENV_LIBRARY, str(missing))
    with pytest.raises(native.LibraryNotFound) as error:
        native.load(reload=True)
    assert str(error.value).startswith(f"the environment variable {native.ENV_LIBRARY} names "
                                       f"{missing}, which does not exist (no other copy is tried)")


def test_the_library_file_name_follows_the_platform():
    assert native.LIBRARY_NAME == "liblightopt.so"  # Linux, the platform built here
    assert [platforms.library_file_name(s) for s in ("linux", "darwin", "win32")] == [
        "liblightopt.so", "liblightopt.dylib", "lightopt.dll"]
    assert platforms.extension_platform("linux", "x86_64") == "linux-x64"
    assert platforms.extension_platform("darwin", "arm64") == "macos-arm64"
    with pytest.raises(OSError, match="no library name for the platform 'plan9'"):
        platforms.library_file_name("plan9")


@pytest.fixture
def restore_library(monkeypatch):
    yield
    monkeypatch.undo()  # before the reload: it patches where the library is looked for
    native.load(reload=True)


def test_a_missing_library_says_where_it_looked_and_how_to_fix_it(monkeypatch, tmp_path,
                                                                   restore_library):
    missing = tmp_path / "nowhere" / native.LIBRARY_NAME
    monkeypatch.delenv(native.ENV_LIBRARY, raising=False)  # no named library: the search
    monkeypatch.setattr(native, "candidate_paths", lambda: [missing])
    with pytest.raises(native.LibraryNotFound) as error:
        native.load(reload=True)
    message = str(error.value)
    assert message.startswith(f"{native.LIBRARY_NAME} not found (looked at: {missing})")
    assert str(missing) in message
    assert "scripts/install-addon.sh" in message and native.ENV_LIBRARY in message
    assert native.load_error() == message  # the panel shows the same text


def test_a_file_that_is_not_a_library_is_reported(monkeypatch, tmp_path, restore_library):
    bogus = tmp_path / native.LIBRARY_NAME
    bogus.write_text("not a shared object")
    monkeypatch.setattr(native, "candidate_paths", lambda: [bogus])
    with pytest.raises(native.LibraryNotFound, match="cannot load"):
        native.load(reload=True)


def test_the_loaded_library_has_the_expected_version(library):
    major, minor = ctypes.c_int(), ctypes.c_int()
    library.lo_version(ctypes.byref(major), ctypes.byref(minor))
    assert major.value == native.VERSION_MAJOR and minor.value >= native.VERSION_MINOR
    assert re.fullmatch(r"\d+\.\d+\.\d+", library.version)
    assert library.phase_name(4) == "merge"
    assert library.phases[4] == "merge" and library.phases[-1] == "build"  # the library's list


def test_a_bad_vertex_raises_invalid_scene_naming_it(context):
    arrays = plane()
    arrays.positions[3, 1] = np.nan
    with pytest.raises(native.InvalidScene, match=r"positions\[3\]\.y is NaN") as error:
        context.scene(arrays)
    assert error.value.status == 2


def test_an_unknown_option_raises_invalid_argument_naming_it(context):
    with pytest.raises(native.InvalidArgument, match="unknown option 'no.such'"):
        context.options({"no.such": "1"})
    with pytest.raises(native.InvalidArgument, match="adam.step"):
        context.options({"adam.step": "-1"})


def test_options_round_trip_as_text(context):
    options = context.options({"method": "lbfgs", "seed": "42"})
    assert options.get("method") == "lbfgs"
    assert options.get("seed") == "42"


def test_evaluate_gives_the_point_light_radiance(context):
    # Thesis eq. 3.2: one light at height h above a diffuse plane gives
    # L = rho P / (4 pi^2 h^2) straight below it.
    albedo, power, height = 0.5, 10.0, 1.5
    scene = context.scene(plane(albedo=albedo, target=0.0))
    lights = packing.make_lights([[0.0, 0.0, height]], [power], flags=[native.LIGHT_FREE_ALL])
    result = scene.evaluate(lights, radiance=True, gradient=True)
    centre = np.argmin(np.linalg.norm(scene.arrays()["positions"], axis=1))
    expected = albedo * power / (4 * math.pi ** 2 * height ** 2)
    np.testing.assert_allclose(result.radiance[centre], expected, rtol=1e-5)
    # Per light the numbers lo_light_parameter_count gives its type.
    assert result.gradient.shape == (context.library.parameter_count(native.LIGHT_POINT),)
    # With a zero target, more power only adds error.
    assert result.gradient[3] > 0


def test_the_plan_names_each_effect_and_follows_the_options(context):
    # A grey target on one open plane: nothing to shadow it, nothing to
    # reflect light back onto it, no colour to optimise.
    scene = context.scene(plane(target=0.2))
    plan = scene.plan()
    assert [plan[e]["on"] for e in ("color", "shadows", "indirect")] == [False, False, False]
    assert len(plan["lines"]) == 6 and all(plan[e]["reason"]
                                           for e in ("color", "shadows", "soft_shadows", "indirect"))
    forced = scene.plan(context.options({"shadows": "on", "color": "on"}))
    assert forced["shadows"]["on"] and forced["color"]["on"]
    assert "forced on" in forced["shadows"]["reason"]


def test_a_dark_scene_has_normalised_objective_one(context):
    result = context.scene(plane()).evaluate()
    assert result.normalized_objective == pytest.approx(1.0)
    assert result.objective == pytest.approx(result.dark_objective)


def test_gltf_round_trip_turns_z_up_to_y_up(context, tmp_path):
    arrays = plane(target=0.2, weight=0.5, albedo=0.25)
    scene = context.scene(arrays)
    lights = packing.make_lights([[0.5, -0.25, 2.0], [0.0, 0.0, 1.0]], [12.0, 3.0],
                                 [[1.0, 0.5, 0.25], [1.0, 1.0, 1.0]])
    path = tmp_path / "scene.glb"
    scene.write_gltf(path, lights, context.options({"up": "z"}))
    loaded = context.load_scene(path)
    back = loaded.arrays()
    x, y, z = arrays.positions.T
    np.testing.assert_allclose(back["positions"], np.stack([x, z, -y], axis=1), atol=1e-6)
    np.testing.assert_allclose(back["target"], arrays.target)
    np.testing.assert_allclose(back["weight"], arrays.weight)
    np.testing.assert_allclose(back["albedo"], arrays.albedo)
    file_lights = loaded.file_lights()
    assert len(file_lights) == 2
    np.testing.assert_allclose(file_lights["position"][0], [0.5, 2.0, 0.25], atol=1e-9)
    np.testing.assert_allclose(file_lights["power"], [12.0, 3.0], rtol=1e-9)
    np.testing.assert_allclose(file_lights["color"][0], [1.0, 0.5, 0.25])


def test_lights_of_the_wrong_type_are_refused(context):
    scene = context.scene(plane())
    with pytest.raises(TypeError, match="LIGHT_DTYPE"):
        scene.evaluate(np.zeros((1, 7)))


def test_a_ceiling_mounting_keeps_the_run_and_the_grid_on_it(context):
    arrays = box_room()
    scene = context.scene(arrays)
    corners = arrays.positions[arrays.triangles]
    ceiling = np.all(np.isclose(corners[:, :, 2], 2.5), axis=1)
    scene.set_mounting(np.where(ceiling, native.MOUNT_CEILING, native.MOUNT_NONE))
    options = context.options({"up": "z", "mounting.hang": "0.3", "dynamic.iterations": "2"})
    np.testing.assert_allclose(scene.grid_lights(2, 2, 5.0, options)["position"][:, 2], 2.2, atol=1e-9)
    run = scene.run(options=options)
    run.execute()
    lights = run.lights()
    assert len(lights) >= 1
    np.testing.assert_allclose(lights["position"][:, 2], 2.2, atol=1e-9)
    assert "Mounting: lights kept 0.3 m off 128 ceiling triangles" in run.explanation()


def test_a_bad_mounting_raises_invalid_argument_naming_it(context):
    scene = context.scene(box_room())
    with pytest.raises(native.LightoptError, match=r"mounting regions\[0\] is empty: min.x = 2 > max.x = 1"):
        scene.set_mounting(regions=[[2, 0, 0, 1, 1, 1]])
    with pytest.raises(native.LightoptError, match=r"mounting\[0\] = 3 is not 0 \(none\)"):
        scene.set_mounting(np.full(scene.counts()[1], 3))
