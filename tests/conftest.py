"""Test fixtures: the hypothesis profile, a CLI runner, and the shipped tasks synthesised
once per session (helpers live in tests/helpers.py)."""

from __future__ import annotations

import os

import pytest
from hypothesis import settings
from typer.testing import CliRunner

from shapecli.app.pipeline import Options, run
from shapecli.cli import app
from shapecli.config import load_task
from tests.helpers import TASKS

# CI runs the property tests on a fixed sequence of examples, so that a submission's result
# does not depend on the draw; locally they explore new examples each run
# (SHAPECLI_EXAMPLES=5000 for a long search).
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture
def runner():
    return CliRunner()


class Shipped:
    """Shipped tasks, each loaded, synthesised and written at most once per session.

    ``task(name)`` the resolved task, ``outcome(name)`` :func:`shapecli.app.pipeline.run`'s
    outcome (design, files, diagnostics), ``design(name)`` its design, ``synth(name)``
    ``shapecli synth``'s output folder and stdout. The results are shared: read them, do
    not change them.
    """

    def __init__(self, root):
        self._root = root
        self._cache: dict = {}

    def _once(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    def task(self, name: str):
        return self._once(("task", name), lambda: load_task(TASKS / f"{name}.yaml"))

    def outcome(self, name: str):
        return self._once(("outcome", name), lambda: run(self.task(name), Options()))

    def design(self, name: str):
        return self.outcome(name).design

    def synth(self, name: str):
        def make():
            out = self._root / name
            result = CliRunner().invoke(
                # two processes (a hand's STEP and renders beside its checks), as on CI's 2 cores
                app,
                ["synth", str(TASKS / f"{name}.yaml"), "--out", str(out), "--jobs", "2"],
            )
            assert result.exit_code == 0, result.output
            return out, result.stdout

        return self._once(("synth", name), make)


@pytest.fixture(scope="session")
def shipped(tmp_path_factory):
    return Shipped(tmp_path_factory.mktemp("shipped"))
