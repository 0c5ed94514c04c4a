"""The lightopt tool on glTF scenes: what it prints and writes, and a clear
one-line error with a non-zero exit code for every kind of bad input."""
import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

import gltf_fixture

TABLE_CENTRE = 6 * 81 + 3 * 7 + 3  # after the room's six 9 x 9 faces


def test_evaluate_prints_the_objective_and_writes_radiance_per_vertex(lightopt, tmp_path):
    scene = gltf_fixture.room(tmp_path / "room.gltf")
    out = tmp_path / "radiance.csv"
    # Direct light only: the closed form below knows nothing of the walls.
    result = lightopt("evaluate", scene, "--out", out, "--indirect", "off")
    assert result.returncode == 0, result.stderr
    assert "lights: 1" in result.stdout
    assert "normalized objective:" in result.stdout
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["vertex", "r", "g", "b"]
    assert len(rows) - 1 == 6 * 81 + 49
    # The table's centre, 2.05 m below the 40 W light: L = rho P / (4 pi^2 h^2).
    expected = 0.7 * 40.0 / (4 * math.pi ** 2 * 2.05 ** 2)
    assert float(rows[1 + TABLE_CENTRE][1]) == pytest.approx(expected, rel=1e-5)


def test_tasks_lists_the_presets_of_en_12464_1(lightopt):
    result = lightopt("tasks")
    assert result.returncode == 0, result.stderr
    rows = {line.split()[0]: line.split()[1:3] for line in result.stdout.splitlines()[1:]}
    assert rows["office.writing"] == ["500", "0.60"]
    assert rows["traffic.corridor"] == ["100", "0.40"]


def test_target_spacing_samples_the_surfaces_and_says_so(lightopt, tmp_path):
    scene = gltf_fixture.room(tmp_path / "room.gltf")
    result = lightopt("evaluate", scene, "--indirect", "off", "--targets-spacing", "0.25")
    assert result.returncode == 0, result.stderr
    line = next(l.strip() for l in result.stdout.splitlines() if l.strip().startswith("target samples:"))
    samples = int(line.split(" - ")[1].split()[0])
    assert line.endswith("0.25 m apart over the surfaces, the painted target interpolated (targets.spacing)")
    assert samples > 6 * 81 + 49  # more samples than the mesh has vertices
    bad = lightopt("evaluate", scene, "--targets-spacing", "-1")
    assert bad.returncode != 0 and "targets.spacing" in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1, bad.stderr


def test_evaluate_prints_the_effects_plan_and_follows_the_flags(lightopt, tmp_path):
    scene = gltf_fixture.room(tmp_path / "room.gltf")
    planned = lightopt("evaluate", scene)
    assert planned.returncode == 0, planned.stderr
    lines = planned.stdout.splitlines()
    start = lines.index("effects plan:")
    assert [line.split(":")[0].strip() for line in lines[start + 1:start + 7]] == [
        "color", "shadows", "soft shadows", "indirect light", "target samples", "uniformity goal"]
    assert "indirect light: on, " in planned.stdout
    direct = lightopt("evaluate", scene, "--indirect", "off")
    assert "  indirect light: off - forced off" in direct.stdout.splitlines()
    objective = lambda out: float(next(l for l in out.splitlines() if l.startswith("objective:")).split()[1])
    assert objective(planned.stdout) != objective(direct.stdout)


def test_a_binary_glb_reads_the_same_as_gltf(lightopt, tmp_path):
    text = lightopt("evaluate", gltf_fixture.room(tmp_path / "room.gltf"))
    binary = lightopt("evaluate", gltf_fixture.room(tmp_path / "room.glb", binary=True))
    assert binary.returncode == 0, binary.stderr
    pick = lambda out: [line for line in out.splitlines() if "objective" in line]
    assert pick(text.stdout) == pick(binary.stdout)


def test_a_dark_scene_has_normalized_objective_one(lightopt, tmp_path):
    result = lightopt("evaluate", gltf_fixture.room(tmp_path / "dark.gltf", lights=()))
    assert result.returncode == 0, result.stderr
    assert "normalized objective: 1 (100.0000%)" in result.stdout


def test_optimize_writes_the_lights_the_report_and_the_log(lightopt, tmp_path):
    scene = gltf_fixture.room(tmp_path / "room.gltf", lights=())
    out, report, log = tmp_path / "lit.gltf", tmp_path / "report.json", tmp_path / "log.csv"
    result = lightopt("optimize", scene, "--out", out, "--report", report, "--log", log,
                      "--insert-threshold", "0.01", "--seed", "3")
    assert result.returncode == 0, result.stderr
    summary = json.loads(report.read_text())
    lights = summary["result"]["lights"]
    assert len(lights) >= 1
    assert summary["result"]["normalized_objective"] < 0.05
    written = json.loads(out.read_text())
    gltf_lights = written["extensions"]["KHR_lights_punctual"]["lights"]
    assert len(gltf_lights) == len(lights)
    for light, gltf in zip(lights, gltf_lights):
        assert gltf["type"] == "point"
        assert gltf["intensity"] * 4 * math.pi / 683 == pytest.approx(light["power_watts"], rel=1e-9)
    rows = list(csv.DictReader(log.open()))
    assert len(rows) == summary["evaluations"]
    assert {row["phase"] for row in rows} >= {"start", "insert", "lbfgs", "adam"}
    # The plan it followed, printed as the report states it.
    lines = result.stdout.splitlines()
    start = lines.index("effects plan:")
    assert [line.strip() for line in lines[start + 1:start + 7]] == summary["effects_plan"]["lines"]
    # The result reads back: evaluating it gives the reported objective.
    again = lightopt("evaluate", out)
    assert again.returncode == 0, again.stderr
    line = next(l for l in again.stdout.splitlines() if l.startswith("normalized objective"))
    assert float(line.split()[2]) == pytest.approx(summary["result"]["normalized_objective"], rel=1e-6)


def test_the_same_seed_gives_the_same_lights(lightopt, tmp_path):
    scene = gltf_fixture.room(tmp_path / "room.gltf", lights=())
    reports = []
    for name in ("a", "b"):
        report = tmp_path / f"{name}.json"
        result = lightopt("optimize", scene, "--out", tmp_path / f"{name}.gltf", "--report", report,
                          "--insert-threshold", "0.01", "--seed", "11")
        assert result.returncode == 0, result.stderr
        reports.append(json.loads(report.read_text())["result"]["lights"])
    assert reports[0] == reports[1]


def test_baselines_start_from_a_grid(lightopt, tmp_path):
    scene = gltf_fixture.room(tmp_path / "room.gltf", lights=())
    report = tmp_path / "report.json"
    result = lightopt("optimize", scene, "--out", tmp_path / "lit.glb", "--report", report,
                      "--method", "lbfgs", "--grid", "2x2", "--grid-power", "5", "--iterations", "20")
    assert result.returncode == 0, result.stderr
    summary = json.loads(report.read_text())
    assert summary["method"] == "lbfgs"
    assert len(summary["checkpoints"][0]["lights"]) == 4
    assert summary["result"]["normalized_objective"] < 1.0


def mutate(tmp_path, change, name="bad.gltf"):
    """Writes the room, lets `change` edit its JSON, and returns the path."""
    return gltf_fixture.edited_room(tmp_path / name, change)


def set_nan_position(doc):
    # Overwrite the first position's x with a NaN in the embedded buffer.
    import base64
    uri = doc["buffers"][0]["uri"]
    head, data = uri.split(",", 1)
    blob = bytearray(base64.b64decode(data))
    blob[0:4] = np.float32(np.nan).tobytes()
    doc["buffers"][0]["uri"] = head + "," + base64.b64encode(bytes(blob)).decode()


BAD_SCENES = {
    "no POSITION": (lambda d: d["meshes"][0]["primitives"][0]["attributes"].pop("POSITION"),
                    "meshes[0].primitives[0] has no POSITION attribute"),
    "index out of range": (lambda d: d["accessors"][d["meshes"][0]["primitives"][6]["indices"]].update(
        bufferView=d["meshes"][0]["primitives"][6]["attributes"]["POSITION"], componentType=5125, count=3),
                           "meshes[0].primitives[6].indices[0] ="),
    "accessor past its view": (lambda d: d["accessors"][0].update(count=10 ** 6),
                               "meshes[0].primitives[0].attributes.POSITION: 1000000 elements do not fit"),
    "normal count mismatch": (lambda d: d["meshes"][0]["primitives"][0]["attributes"].update(
        NORMAL=d["meshes"][0]["primitives"][6]["attributes"]["NORMAL"]),
                              "meshes[0].primitives[0].attributes.NORMAL has 49 elements, but POSITION has 81"),
    "directional light": (lambda d: d["extensions"]["KHR_lights_punctual"]["lights"][0].update(
        type="directional"),
                          "lights[0] ('') is a directional light; lightopt models point and spot lights "
                          "(and area lights in extras)"),
    "spot cone": (lambda d: d["extensions"]["KHR_lights_punctual"]["lights"][0].update(
        type="spot", spot={"innerConeAngle": 0.8, "outerConeAngle": 0.7}),
                  "lights[0].spot: innerConeAngle = 0.8, outerConeAngle = 0.7 are not 0 <= inner < outer <= pi/2"),
    "albedo out of range": (lambda d: d["materials"][0]["pbrMetallicRoughness"].update(
        baseColorFactor=[-0.5, 0.7, 0.7, 1]), "materials[0].pbrMetallicRoughness.baseColorFactor[0] = -0.5"),
    "NaN position": (set_nan_position, "meshes[0].primitives[0].attributes.POSITION[0][0] is not finite"),
    "lines": (lambda d: d["meshes"][0]["primitives"][0].update(mode=1),
              "meshes[0].primitives[0]: mode 1 (LINES) is not supported"),
    "node cycle": (lambda d: d["nodes"][0].update(children=[0]), "nodes[0] is reached twice"),
    "bad mesh index": (lambda d: d["nodes"][0].update(mesh=7), "mesh index 7 is out of range (1 meshes)"),
    # Found by fuzz_gltf: a float index of -8.4e21 reached a cast to uint32.
    "float indices": (lambda d: d["accessors"][d["meshes"][0]["primitives"][0]["indices"]].update(
        componentType=5126), "meshes[0].primitives[0].indices: component type FLOAT (5126) is not an index type"),
}


@pytest.mark.parametrize("case", sorted(BAD_SCENES))
def test_a_bad_scene_gets_an_error_naming_the_element(lightopt, tmp_path, case):
    change, message = BAD_SCENES[case]
    result = lightopt("evaluate", mutate(tmp_path, change))
    assert result.returncode != 0
    assert message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr


@pytest.mark.parametrize("name, content, message", [
    ("missing.gltf", None, "missing.gltf"),
    ("text.gltf", b"this is not json", "text.gltf"),
    ("truncated.glb", b"glTF\x02\x00\x00\x00\xff\xff", "truncated.glb"),
    ("model.obj", b"v 0 0 0\n", "unknown scene format '.obj' (expected .gltf, .glb or .bsp)"),
])
def test_an_unreadable_file_gets_an_error_naming_it(lightopt, tmp_path, name, content, message):
    path = tmp_path / name
    if content is not None:
        path.write_bytes(content)
    result = lightopt("evaluate", path)
    assert result.returncode != 0
    assert message in result.stderr
    assert result.stderr.startswith("lightopt: error:")


# Where each format is cut, given the good file's length: for .glb the empty
# file and the header's edges (12 bytes, then the first chunk's 8), for both
# the middle and just short of the end.
TRUNCATIONS = {
    ".glb": lambda n: (0, 11, 12, 20, n // 2, n - 1),
    ".gltf": lambda n: (1, 100, n // 3, n - 2),
}


@pytest.mark.parametrize("suffix", sorted(TRUNCATIONS))
def test_a_truncated_copy_of_a_good_scene_file_is_refused_at_every_length(lightopt, tmp_path, suffix):
    good = gltf_fixture.room(tmp_path / f"good{suffix}", binary=suffix == ".glb").read_bytes()
    for length in TRUNCATIONS[suffix](len(good)):
        path = tmp_path / f"cut{length}{suffix}"
        path.write_bytes(good[:length])
        result = lightopt("evaluate", path)
        assert result.returncode != 0, length
        assert f"cut{length}{suffix}" in result.stderr


@pytest.mark.parametrize("args, message", [
    (["--adam-step", "fast"], "option adam.step: 'fast' is not a number"),
    (["--method", "newton"], "option method: 'newton' is not one of dynamic adam lbfgs"),
    (["--merge-threshold", "-1"], "option merge.threshold: '-1' is not a number in [0, inf]"),
    (["--grid", "3"], "--grid '3' is not of the form NxM"),
])
def test_a_bad_option_value_gets_an_error_naming_it(lightopt, tmp_path, args, message):
    scene = gltf_fixture.room(tmp_path / "room.gltf")
    result = lightopt("optimize", scene, "--out", tmp_path / "out.gltf", *args)
    assert result.returncode != 0
    assert message in result.stderr
    assert not (tmp_path / "out.gltf").exists()


def test_an_unknown_option_is_refused(lightopt, tmp_path):
    result = lightopt("optimize", gltf_fixture.room(tmp_path / "room.gltf"), "--out", tmp_path / "o.gltf",
                      "--adam-stepsize", "1")
    assert result.returncode != 0
    assert "--adam-stepsize" in result.stderr


def test_a_failed_write_leaves_no_partial_file(lightopt, tmp_path):
    scene = gltf_fixture.room(tmp_path / "room.gltf", lights=())
    result = lightopt("optimize", scene, "--out", tmp_path / "no" / "such" / "dir.gltf")
    assert result.returncode != 0
    assert "cannot write" in result.stderr
    assert list(tmp_path.iterdir()) == [tmp_path / "room.gltf"]


# ---- more bad input (issue 7): each gets one line naming what is wrong and a
# non-zero exit code, within the subprocess timeout (no hang).

def put_the_light_beyond_the_largest_double(doc):
    # 1e308 in the light's node and 1e308 in a new parent: finite numbers whose
    # world transform is not.
    light = next(i for i, n in enumerate(doc["nodes"]) if "KHR_lights_punctual" in n.get("extensions", {}))
    doc["nodes"][light]["translation"] = [1e308, 0, 0]
    doc["nodes"].append({"translation": [1e308, 0, 0], "children": [light]})
    roots = doc["scenes"][0]["nodes"]
    roots[roots.index(light)] = len(doc["nodes"]) - 1


BAD_FILE_LIGHTS = {
    "negative intensity": (lambda d: d["extensions"]["KHR_lights_punctual"]["lights"][0].update(intensity=-5.0),
                           "lights[0].intensity = -5 is not a finite, non-negative number"),
    "colour above one": (lambda d: d["extensions"]["KHR_lights_punctual"]["lights"][0].update(color=[1, 2, 1]),
                         "lights[0].color[1] = 2 is outside [0, 1]"),
    "light index out of range": (lambda d: d["nodes"][-1]["extensions"]["KHR_lights_punctual"].update(light=9),
                                 "refers to light 9, out of range (1 lights)"),
    "non-finite light transform": (put_the_light_beyond_the_largest_double, "is not finite"),
    "indices accessor out of range": (lambda d: d["meshes"][0]["primitives"][6].update(indices=99),
                                      "indices accessor out of bounds"),
    "external buffer missing": (lambda d: d["buffers"][0].update(uri="missing.bin"), "missing.bin"),
    "IES profile not text": (lambda d: d["nodes"][-1].update(extras={"lightopt_ies": 3}),
                             "nodes[1].extras.lightopt_ies is not a string (the IES file's text)"),
    "IES profile unreadable": (lambda d: d["nodes"][-1].update(extras={"lightopt_ies": "IESNA:LM-63-2002\nTILT=NONE\n1"}),
                               "nodes[1].extras.lightopt_ies: "),
}


@pytest.mark.parametrize("case", sorted(BAD_FILE_LIGHTS))
def test_a_bad_file_light_or_reference_gets_an_error_naming_it(lightopt, tmp_path, case):
    change, message = BAD_FILE_LIGHTS[case]
    for command in (["evaluate"], ["optimize", "--out", tmp_path / "out.gltf"]):
        result = lightopt(command[0], mutate(tmp_path, change), *command[1:])
        assert result.returncode != 0, result.stdout
        assert message in result.stderr, result.stderr
        assert len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert not (tmp_path / "out.gltf").exists()


@pytest.mark.parametrize("name, make, message", [
    ("folder.gltf", lambda p: p.mkdir(), "folder.gltf: not a regular file"),
    ("empty.gltf", lambda p: p.write_bytes(b""), "empty.gltf"),
    ("empty.glb", lambda p: p.write_bytes(b""), "empty.glb"),
    ("nul.gltf", lambda p: p.write_bytes(b"\0" * 64), "nul.gltf"),
    ("not-glb.glb", lambda p: p.write_text('{"asset": {"version": "2.0"}}'), "not-glb.glb"),
    ("no-scene.gltf", lambda p: p.write_text('{"asset": {"version": "2.0"}}'), "no-scene.gltf: the file has no scene"),
])
def test_a_file_that_is_no_scene_gets_an_error_naming_it(lightopt, tmp_path, name, make, message):
    path = tmp_path / name
    make(path)
    result = lightopt("evaluate", path)
    assert result.returncode != 0
    assert message in result.stderr, result.stderr
    assert result.stderr.startswith("lightopt: error:")


@pytest.mark.parametrize("args, message", [
    (["--grid", "0x3"], "--grid '0x3' is not of the form NxM"),
    (["--grid", "2x-1"], "--grid '2x-1' is not of the form NxM"),
    # --grid-power is the option grid.power, checked by the registry.
    (["--grid", "2x2", "--grid-power", "-1"], "option grid.power: '-1' is not a number in [0, inf]"),
    (["--grid", "2x2", "--grid-power", "nan"], "option grid.power: 'nan' is not a number in [0, inf]"),
    (["--adam-step", "nan"], "option adam.step: 'nan' is not a number in [1e-12, inf]"),
    (["--adam-step", "inf"], "option adam.step: 'inf' is not a number"),
    (["--max-lights", "0"], "option max_lights: '0' is not an integer in [1, 1073741824]"),
    (["--seed", "-1"], "option seed: '-1' is not an integer"),
    (["--adam-iterations", "1e3"], "option adam.iterations: '1e3' is not an integer"),
    (["--adam-beta1", "1"], "option adam.beta1: '1' is not a number in [0, 0.999999]"),
    (["--up", "w"], "option up: 'w' is not one of x y z"),
    (["--merge-enabled", "maybe"], "option merge.enabled: 'maybe' is not true or false"),
    (["--grid", "3x3", "--max-lights", "4"], "the run starts with 9 lights, more than max_lights = 4"),
])
def test_more_bad_option_values_get_an_error_naming_them(lightopt, tmp_path, args, message):
    scene = gltf_fixture.room(tmp_path / "room.gltf")
    result = lightopt("optimize", scene, "--out", tmp_path / "out.gltf", *args)
    assert result.returncode != 0
    assert message in result.stderr, result.stderr
    assert not (tmp_path / "out.gltf").exists()


def test_an_unknown_subcommand_or_a_missing_argument_is_refused(lightopt, tmp_path):
    assert lightopt("simulate").returncode != 0
    assert lightopt("optimize", gltf_fixture.room(tmp_path / "room.gltf")).returncode != 0  # no --out
    assert lightopt("evaluate").returncode != 0


def normalized_objective(result):
    assert result.returncode == 0, result.stderr
    line = next(l for l in result.stdout.splitlines() if l.startswith("normalized objective"))
    return float(line.split()[2])


def test_an_ies_profile_in_a_lights_extras_reads_and_converts_back(lightopt, tmp_path):
    profile = (Path(__file__).parents[2] / "scenes" / "ies" / "asymmetric_downlight.ies").read_text()

    def aim_down_with_the_profile(doc):
        # The room's lamp turned to shine down (-y: a quarter turn about x), with the profile.
        doc["nodes"][-1].update(rotation=[-math.sqrt(0.5), 0, 0, math.sqrt(0.5)], extras={"lightopt_ies": profile})

    scene = gltf_fixture.edited_room(tmp_path / "ies.gltf", aim_down_with_the_profile)
    bare = normalized_objective(lightopt("evaluate", gltf_fixture.room(tmp_path / "bare.gltf"), "--indirect", "off"))
    shaped = normalized_objective(lightopt("evaluate", scene, "--indirect", "off"))
    assert abs(shaped - bare) > 1e-3 * bare  # the profile is applied
    out = tmp_path / "out.gltf"
    converted = lightopt("convert", scene, out)
    assert converted.returncode == 0, converted.stderr
    written = [n for n in json.loads(out.read_text())["nodes"] if "lightopt_ies" in n.get("extras", {})]
    assert len(written) == 1 and written[0]["extras"]["lightopt_ies"] == profile
    assert normalized_objective(lightopt("evaluate", out, "--indirect", "off")) == pytest.approx(shaped, rel=1e-9)
