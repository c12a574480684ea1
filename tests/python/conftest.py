"""Fixtures of the tenon module's tests: the examples, the CLI of the same build, shared domains."""

import os
import pathlib
import subprocess

import pytest

import tenon

SOURCE_DIR = pathlib.Path(os.environ.get("TENON_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
CHAIR = SOURCE_DIR / "examples" / "chair.yaml"
SMALL_PAIR = SOURCE_DIR / "tests" / "data" / "small_pair.yaml"


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: builds the chair's domains (seconds)")


def run_cli(*args):
    """Runs the tenon command of this build; returns the completed process."""
    binary = os.environ.get("TENON_BINARY", str(SOURCE_DIR / "build" / "tenon"))
    return subprocess.run([binary, *map(str, args)], capture_output=True, text=True, check=False)


@pytest.fixture(scope="session")
def small_pair():
    return tenon.load_problem(str(SMALL_PAIR))


@pytest.fixture(scope="session")
def small_pair_domains(small_pair):
    return small_pair.build_domains()


@pytest.fixture(scope="session")
def chair():
    return tenon.load_problem(str(CHAIR))


@pytest.fixture(scope="session")
def chair_domains(chair):
    return chair.build_domains()
