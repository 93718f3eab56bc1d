"""Every function against the command line on the same input: the same
documents, the same numbers to the last bit (JSON numbers are written
shortest round-trip, so json.loads gives back the exact doubles)."""

import io

import numpy as np
import pytest

import limbmatch
from conftest import PROBLEMS, cli, cli_json, problem, write_json

LIMB_FILES = ["sys_h.json", "sys_h_kinematic.json", "transfemoral_winter.json",
              "dantchev_table1.json"]


@pytest.mark.parametrize("name", LIMB_FILES)
def test_coefficients_match_cli(name):
    assert limbmatch.coefficients(problem(name)) == cli_json("coeffs", PROBLEMS / name)


@pytest.mark.parametrize("name", LIMB_FILES)
@pytest.mark.parametrize("gravity", [9.81, 1.62])
def test_modes_match_cli(name, gravity):
    expected = cli_json("modes", PROBLEMS / name, "--gravity", gravity)
    assert limbmatch.modes(problem(name), gravity=gravity) == expected


def sample_arrays(doc):
    """The CLI's samples as the module's columns."""
    samples = doc["samples"]
    return {k: np.array([s[k] for s in samples]) for k in samples[0]}


@pytest.mark.parametrize("name", ["sys_h_swing.json", "dantchev_fig3_swing.json",
                                  "dantchev_fig4_swing.json"])
@pytest.mark.parametrize("path", ["bodies", "coefficients"])
def test_simulate_matches_cli(name, path):
    doc = problem(name)
    expected = cli_json("simulate", PROBLEMS / name, "--path", path)
    result = limbmatch.simulate(doc["limb"], doc["scenario"], path=path)
    assert result.to_dict() == expected
    assert (result.status, result.path, result.end_time, result.steps) == (
        expected["status"], path, expected["end_time"], expected["steps"])
    assert result.rhs_evaluations == expected["rhs_evaluations"]
    assert result.scenario == expected["scenario"]
    assert result.events == expected["events"]
    assert len(result) == len(expected["samples"])
    columns = sample_arrays(expected)
    assert set(result.samples) == set(columns)
    for key, column in columns.items():
        got = result.samples[key]
        assert got.shape == column.shape, key
        assert np.array_equal(got, column), key  # bit for bit: no tolerance
        assert not got.flags.writeable


def test_to_pandas_matches_cli_csv(tmp_path, sys_h_swing):
    pandas = pytest.importorskip("pandas")
    csv = tmp_path / "swing.csv"
    cli("simulate", PROBLEMS / "sys_h_swing.json", "--csv", csv)
    expected = pandas.read_csv(csv, float_precision="round_trip")
    frame = limbmatch.simulate(sys_h_swing["limb"], sys_h_swing["scenario"]).to_pandas()
    assert list(frame.columns) == list(expected.columns)
    frame["locked"] = frame["locked"].astype(int)
    pandas.testing.assert_frame_equal(frame, expected, check_exact=True)


def without_timings(doc):
    """A search or results document without what differs from run to run, and
    the job's source (the CLI's file name; "job" for a dict)."""
    if isinstance(doc, dict):
        return {k: without_timings(v) for k, v in doc.items()
                if k not in ("seconds", "run_id", "source")}
    if isinstance(doc, list):
        return [without_timings(v) for v in doc]
    return doc


@pytest.mark.parametrize("name", ["sys_h_kinematic.json", "sys_h_full.json",
                                  "dantchev_two_mass_prosthesis.json"])
def test_search_matches_cli(name):
    expected = cli_json("search", PROBLEMS / name, "--threads", 2)
    got = limbmatch.search(problem(name), threads=2)
    assert without_timings(got) == without_timings(expected)


def test_run_matches_cli_results_json(tmp_path):
    import json
    cli("run", PROBLEMS / "sys_h_kinematic.json", "--out", tmp_path / "cli", "--threads", 2,
        "--quiet")
    expected = json.loads((tmp_path / "cli" / "results.json").read_text())
    got = limbmatch.run(problem("sys_h_kinematic.json"), out=tmp_path / "py", threads=2)
    assert without_timings(got) == without_timings(expected)
    written = json.loads((tmp_path / "py" / "results.json").read_text())
    assert written == got
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == sorted(
        p.name for p in (tmp_path / "cli").iterdir())


def test_run_without_out_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    doc = limbmatch.run(problem("sys_h_kinematic.json"), threads=1)
    assert doc["finished"] == ["search", "refine", "verify"]
    assert list(tmp_path.iterdir()) == []


def test_validate_matches_cli():
    for name in ["sys_h_kinematic.json", "sys_h_kinematic_grid.json", "sys_h_full.json"]:
        expected = cli_json("validate", PROBLEMS / name)
        got = limbmatch.validate(problem(name))
        expected.pop("estimated_search_seconds", None)
        got.pop("estimated_search_seconds", None)
        expected.pop("refusal", None)
        got.pop("refusal", None)
        assert got == expected


def test_numpy_values_are_accepted(sys_h_swing):
    """numpy scalars and arrays read as the numbers they hold."""
    limb = sys_h_swing["limb"]
    shank = dict(limb["shank"], length=np.float64(0.5),
                 masses=[{"mass": np.float32(m), "position": p}
                         for m, p in np.array([[2.0, 0.1], [1.5, 0.3]])])
    thigh = dict(limb["thigh"], masses=[{"mass": np.int64(4), "position": 0.2},
                                        {"mass": 3.5, "position": 0.4}])
    assert limbmatch.coefficients({"thigh": thigh, "shank": shank}) == \
        limbmatch.coefficients(limb)
