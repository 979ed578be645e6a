"""Test fixtures: the hypothesis profile, a CLI runner, and the shipped tasks synthesised
once per test run (helpers live in tests/helpers.py)."""

from __future__ import annotations

import fcntl
import os
import pickle
import shutil
from pathlib import Path

import pytest
from hypothesis import settings
from typer.testing import CliRunner

from shapecli.app.pipeline import Options, run
from shapecli.cli import app
from shapecli.config import load_task
from shapecli.design.derive import derived_task
from shapecli.synth import synthesize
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
    """Shipped tasks, each loaded, synthesised and written at most once per test run.

    ``task(name)`` the resolved task, ``derived(name)`` it with its ``auto`` values found,
    ``solution(name)`` its synthesis as loaded, ``outcome(name)``
    :func:`shapecli.app.pipeline.run`'s outcome (design, files, diagnostics),
    ``design(name)`` its design, ``synth(name)`` ``shapecli synth``'s output folder and
    stdout. The results are shared: read them, do not change them.

    Under pytest-xdist every worker has its own ``Shipped``, but the outcomes and the synth
    folders are made once per run: the first worker to ask makes it, under a lock, in
    ``shared`` (the run's temporary folder, which every worker sees), and the others wait
    for it and read it (an outcome pickled, a synth folder as the CLI wrote it). The MLab
    Hand is so synthesised once for the run by ``outcome`` (run() in this process) and once
    by ``synth`` (the CLI's two-process run), which app/test_hand_run.py compares.
    """

    def __init__(self, shared: Path):
        self._shared = shared
        self._cache: dict = {}

    def _once(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    def _once_per_run(self, kind: str, name: str, make, dump, load):
        """``make(folder)``'s result, made by the first process of the run to ask:
        ``dump(result, folder)`` writes it into ``folder`` and ``load(folder)`` reads it
        back. An object that cannot be pickled (a planar task's plans hold lambdas, which
        only cloudpickle writes) is made by each process that asks, as before."""
        folder = self._shared / f"{kind}-{name}"
        with open(self._shared / f"{kind}-{name}.lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
            if (folder / "done").exists():
                return load(folder)
            if not (folder / "local").exists():
                shutil.rmtree(folder, ignore_errors=True)  # what a failed attempt left
                folder.mkdir()
                result = make(folder)
                try:
                    dump(result, folder)
                except (pickle.PicklingError, AttributeError, TypeError):
                    (folder / "local").touch()  # not shareable: each process makes its own
                    return result
                (folder / "done").touch()
                return load(folder)
        return make(None)

    def task(self, name: str):
        return self._once(("task", name), lambda: load_task(TASKS / f"{name}.yaml"))

    def derived(self, name: str):
        """The task with its ``auto`` grasp values found (a hand's: one synthesis without
        those grasps; :func:`shapecli.design.derive.derived_task`)."""

        def make(_folder):
            return derived_task(self.task(name))

        return self._once(
            ("derived", name),
            lambda: self._once_per_run("derived", name, make, _dump_pickle, _load_pickle),
        )

    def solution(self, name: str):
        """:func:`shapecli.synth.synthesize` of the task as loaded (a hand's: the finger made
        without its ``auto`` grasps, which derived_task measures on)."""

        def make(_folder):
            return synthesize(self.task(name))

        return self._once(
            ("solution", name),
            lambda: self._once_per_run("solution", name, make, _dump_pickle, _load_pickle),
        )

    def outcome(self, name: str):
        def make(_folder):
            # a hand's task derived once for the run (run() derives it again otherwise; a
            # derived task is left as it is)
            task = self.derived(name) if self.task(name).hand is not None else self.task(name)
            return run(task, Options())

        return self._once(
            ("outcome", name),
            lambda: self._once_per_run("outcome", name, make, _dump_pickle, _load_pickle),
        )

    def design(self, name: str):
        return self.outcome(name).design

    def synth(self, name: str):
        def make(folder):
            out = folder / "out"
            result = CliRunner().invoke(
                # two processes (a hand's STEP and renders beside its checks), as on CI's 2 cores
                app,
                ["synth", str(TASKS / f"{name}.yaml"), "--out", str(out), "--jobs", "2"],
            )
            assert result.exit_code == 0, result.output
            return result.stdout

        def dump(stdout, folder):
            (folder / "stdout.txt").write_text(stdout, encoding="utf-8")

        def load(folder):
            return folder / "out", (folder / "stdout.txt").read_text(encoding="utf-8")

        return self._once(
            ("synth", name), lambda: self._once_per_run("synth", name, make, dump, load)
        )


def _dump_pickle(result, folder: Path) -> None:
    # cloudpickle (with the distributed extra) writes the lambdas a planar task's plans
    # hold, which pickle cannot; pickle reads what either wrote
    try:
        from cloudpickle import dumps
    except ImportError:
        dumps = pickle.dumps
    data = dumps(result)  # before the file: a failure leaves none
    (folder / "result.pickle").write_bytes(data)


def _load_pickle(folder: Path):
    return pickle.loads((folder / "result.pickle").read_bytes())


@pytest.fixture(scope="session")
def shipped(tmp_path_factory):
    """The shipped tasks' results, shared by every test of the run (see :class:`Shipped`)."""
    if os.environ.get("PYTEST_XDIST_WORKER") is None:  # one process: this session's own folder
        return Shipped(tmp_path_factory.mktemp("shipped"))
    # xdist workers: the run's folder (each worker's basetemp is inside it), seen by all
    shared = tmp_path_factory.getbasetemp().parent / "shipped"
    shared.mkdir(exist_ok=True)
    return Shipped(shared)


@pytest.fixture
def mlab_synth(shipped):
    """`shapecli synth tasks/mlab_hand.resolved.yaml`: its output folder and stdout."""
    return shipped.synth("mlab_hand.resolved")


@pytest.fixture
def design_of(shipped):
    """A shipped task and its design file's dict (synthesised once per run)."""
    return lambda name: (shipped.task(name), shipped.outcome(name).design_dict)


@pytest.fixture(scope="session")
def mesh_hands(tmp_path_factory):
    """``mesh_hands(name)``: the design dict of a three-finger hand enveloping one object
    (tests/helpers.py, ENVELOPING_HAND), synthesised once per process: ``sphere`` (spheres
    r = 0.75 to 1.5 in), ``ico`` (the same as an icosphere mesh of 5120 faces, its
    vertices on the sphere, a 3-fold axis along z: one strip for the three fingers) or
    ``peanut`` (two balls' union, not convex, scale 0.8 to 1.2)."""
    from tests.helpers import mesh_hand_design, peanut_mesh, upright_icosphere

    folder = tmp_path_factory.mktemp("mesh_hands")
    made: dict = {}

    def design(name: str) -> dict:
        if name in made:
            return made[name]
        if name == "sphere":
            grasp, mesh = {"type": "circular_enveloping", "radius": [0.75, 1.5]}, None
        elif name == "ico":
            ico = upright_icosphere(4, face_to=(0.0, 0.0, 1.0))
            grasp = {"type": "mesh", "object": {"mesh": "ico.stl"}, "scale": [0.75, 1.5]}
            mesh = (ico.vertices, ico.faces)
        else:
            grasp = {"type": "mesh", "object": {"mesh": "peanut.stl"}, "scale": [0.8, 1.2]}
            mesh = peanut_mesh()
        made[name] = mesh_hand_design(folder, name, grasp, mesh)
        return made[name]

    return design
