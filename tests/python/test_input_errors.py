"""Bad input raises limbmatch.InputError naming each problem by JSON path,
as the command line does for the same JSON in a file; it never crashes."""

import copy
import math

import pytest

import limbmatch
from conftest import cli, problem, write_json


def swing():
    return problem("sys_h_swing.json")


def problems_of(call, *args, **kwargs):
    with pytest.raises(limbmatch.InputError) as caught:
        call(*args, **kwargs)
    error = caught.value
    assert isinstance(error, ValueError)
    assert error.problems, str(error)
    for path, reason in error.problems:
        assert reason
        assert f"{path}: {reason}" in str(error)
    return error


def paths(error):
    return [p for p, _ in error.problems]


def test_input_error_is_exported():
    assert issubclass(limbmatch.InputError, ValueError)
    assert limbmatch.InputError.__module__ == "limbmatch"


def bad_limbs():
    """(name, limb, a path that must be named)."""
    limb = swing()["limb"]
    cases = []

    def case(name, path, edit):
        doc = copy.deepcopy(limb)
        edit(doc)
        cases.append(pytest.param(doc, path, id=name))

    case("negative_length", "thigh.length", lambda d: d["thigh"].update(length=-0.6))
    case("string_for_number", "shank.masses[1].mass",
         lambda d: d["shank"]["masses"][1].update(mass="heavy"))
    case("missing_field", "shank.length", lambda d: d["shank"].pop("length"))
    case("unknown_key", "thigh.colour", lambda d: d["thigh"].update(colour="red"))
    case("mass_beyond_link", "thigh.masses[0].position",
         lambda d: d["thigh"]["masses"][0].update(position=0.9))
    case("nan", "thigh.masses[0].mass", lambda d: d["thigh"]["masses"][0].update(mass=math.nan))
    case("infinity", "shank.length", lambda d: d["shank"].update(length=math.inf))
    case("set_value", "thigh.masses", lambda d: d["thigh"].update(masses={1, 2}))
    case("non_string_key", "shank", lambda d: d["shank"].update({3: 4}))
    case("array_for_object", "thigh", lambda d: d.update(thigh=[1, 2]))
    case("negative_mass", "shank.masses[0].mass",
         lambda d: d["shank"]["masses"][0].update(mass=-2.0))
    case("huge_integer", "thigh.length", lambda d: d["thigh"].update(length=10 ** 400))
    return cases


@pytest.mark.parametrize("limb, path", bad_limbs())
def test_bad_limb(limb, path):
    error = problems_of(limbmatch.coefficients, limb)
    assert error.source == "limb"
    assert path in paths(error), error.problems
    problems_of(limbmatch.modes, limb)


def test_bad_limb_matches_cli(tmp_path):
    """The same problems as `limbmatch coeffs` reports for the file."""
    limb = swing()["limb"]
    limb["thigh"]["length"] = -1
    limb["shank"]["masses"][0]["position"] = "far"
    limb["shank"]["extra"] = True
    file = write_json(tmp_path / "limb.json", limb)
    done = cli("coeffs", file, check=False)
    assert done.returncode == 2
    error = problems_of(limbmatch.coefficients, limb)
    expected = [line.split(": ", 1)[1] for line in done.stderr.strip().splitlines()]
    assert [f"{p}: {r}" for p, r in error.problems] == expected


def test_not_a_dict():
    assert paths(problems_of(limbmatch.coefficients, "problems/sys_h.json")) == [""]
    problems_of(limbmatch.coefficients, None)


def test_too_deep():
    deep = {}
    node = deep
    for _ in range(100):
        node["x"] = {}
        node = node["x"]
    problems_of(limbmatch.coefficients, deep)
    loop = []
    loop.append(loop)  # a list that holds itself: stopped by the depth limit
    problems_of(limbmatch.coefficients, {"thigh": loop, "shank": {}})


def test_bad_gravity():
    error = problems_of(limbmatch.modes, swing()["limb"], gravity=-1.0)
    assert paths(error) == ["gravity"]
    problems_of(limbmatch.modes, swing()["limb"], gravity=math.nan)


def test_bad_scenario_paths():
    doc = swing()
    doc["scenario"]["duration"] = -2
    doc["scenario"]["tolerance"]["relative"] = "tight"
    doc["limb"]["thigh"]["length"] = 0
    error = problems_of(limbmatch.simulate, doc["limb"], doc["scenario"])
    assert error.source == "simulate"
    assert {"scenario.duration", "scenario.tolerance.relative", "limb.thigh.length"} <= set(
        paths(error))


def test_foot_inside_a_surface():
    doc = swing()
    doc["scenario"]["surfaces"][0]["x"] = -0.3  # the foot starts at x = -0.64 m, behind it
    error = problems_of(limbmatch.simulate, doc["limb"], doc["scenario"])
    assert paths(error) == ["scenario.surfaces[0]"]
    error = problems_of(limbmatch.simulate_many, [swing()["limb"], doc["limb"]], doc["scenario"])
    assert paths(error) == ["scenarios.surfaces[0]", "scenarios.surfaces[0]"]
    assert "(limbs[1])" in error.problems[1][1]


def test_bad_path_and_threads():
    doc = swing()
    assert paths(problems_of(limbmatch.simulate, doc["limb"], doc["scenario"], path="x")) == [
        "path"]
    assert "threads" in paths(problems_of(limbmatch.simulate_many, [doc["limb"]],
                                          doc["scenario"], threads=-1))
    assert paths(problems_of(limbmatch.search, problem("sys_h_kinematic.json"),
                             threads=-3)) == ["threads"]


def test_bad_batch_paths():
    doc = swing()
    bad = copy.deepcopy(doc["limb"])
    bad["shank"]["length"] = -1
    error = problems_of(limbmatch.simulate_many, [doc["limb"], bad], doc["scenario"])
    assert paths(error) == ["limbs[1].shank.length"]
    error = problems_of(limbmatch.simulate_many, [doc["limb"]] * 2, [doc["scenario"]])
    assert "scenarios" in paths(error)
    scenario = copy.deepcopy(doc["scenario"])
    scenario["sample_interval"] = 0
    error = problems_of(limbmatch.simulate_many, [doc["limb"]] * 2, [doc["scenario"], scenario])
    assert paths(error) == ["scenarios[1].sample_interval"]
    problems_of(limbmatch.simulate_many, doc["limb"], doc["scenario"])  # a dict, not a list


def test_bad_job():
    job = problem("sys_h_kinematic.json")
    job["limbmatch"] = 7
    job["search"]["position_step"] = -0.05
    job["objectives"].append("fastest")
    del job["reference"]["shank"]
    error = problems_of(limbmatch.search, job)
    assert error.source == "job"
    got = set(paths(error))
    assert {"limbmatch", "search.position_step", "reference.shank"} <= got, error.problems
    assert any(p.startswith("objectives[5]") for p in got), error.problems
    problems_of(limbmatch.run, job)
    problems_of(limbmatch.validate, job)


def test_grid_too_large_needs_force():
    job = problem("sys_h_kinematic.json")
    job["search"]["max_points"] = 10
    error = problems_of(limbmatch.search, job)
    assert "force=True" in str(error)


def test_output_directory_that_is_a_file(tmp_path):
    file = tmp_path / "taken"
    file.write_text("")
    problems_of(limbmatch.run, problem("sys_h_kinematic.json"), out=file)
