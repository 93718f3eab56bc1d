"""Shared helpers for the Python module's tests: the command line beside the
module (LIMBMATCH_CLI) and the shipped problems (LIMBMATCH_SOURCE_DIR/problems)."""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("LIMBMATCH_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
CLI = os.environ.get("LIMBMATCH_CLI", str(SOURCE_DIR / "build" / "limbmatch"))
PROBLEMS = SOURCE_DIR / "problems"


def problem(name):
    """A shipped problem file as a dict."""
    return json.loads((PROBLEMS / name).read_text())


def cli(*args, check=True):
    """Runs the command line; returns the CompletedProcess (text)."""
    done = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        command = " ".join(map(str, args))
        raise AssertionError(f"limbmatch {command}: {done.returncode}\n{done.stderr}")
    return done


def cli_json(*args):
    """What the command line prints on stdout, parsed."""
    return json.loads(cli(*args).stdout)


def write_json(path, doc):
    path.write_text(json.dumps(doc))
    return path


@pytest.fixture
def sys_h_swing():
    return problem("sys_h_swing.json")
