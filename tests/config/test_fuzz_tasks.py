"""Mangled task files never produce a traceback: solved, or a one-line error and exit 2.

Each example takes a shipped task and replaces one value anywhere in it by junk (wrong
types, NaN, huge or empty values, nested junk), or feeds raw bytes.
"""

import os
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shapecli.cli import app
from tests.helpers import SHIPPED, SPATIAL

junk = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**12), 10**12)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=8),
    lambda children: (
        st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=6), children, max_size=3)
    ),
    max_leaves=6,
)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


def _delete(node, path):
    if not path:
        return node
    head, rest = path[0], path[1:]
    if isinstance(node, dict):
        if not rest:
            return {k: v for k, v in node.items() if k != head}
        return {k: (_delete(v, rest) if k == head else v) for k, v in node.items()}
    if not rest:
        return [v for i, v in enumerate(node) if i != head]
    return [(_delete(v, rest) if i == head else v) for i, v in enumerate(node)]


def _replace(node, path, value):
    if not path:
        return value
    head, rest = path[0], path[1:]
    if isinstance(node, dict):
        return {k: (_replace(v, rest, value) if k == head else v) for k, v in node.items()}
    return [(_replace(v, rest, value) if i == head else v) for i, v in enumerate(node)]


BASES = [yaml.safe_load(p.read_text()) for p in SHIPPED]
EXAMPLES = int(os.environ.get("SHAPECLI_EXAMPLES", 500))


def _check(runner, tmp_root, text: bytes):
    # hypothesis reuses the function-scoped tmp_path across examples: one folder each
    tmp_path = Path(tempfile.mkdtemp(dir=tmp_root))
    task = tmp_path / "fuzz.yaml"
    task.write_bytes(text)
    out = tmp_path / "out"
    # the exports' own bad input is caught when the task loads (its `export` section):
    # writing the files of the tasks that solve adds minutes and no error path
    result = runner.invoke(app, ["synth", str(task), "--out", str(out), "--no-export"])
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(
        result.exception
    )
    assert result.exit_code in (0, 1, 2), result.output
    if result.exit_code == 2:
        assert "Traceback" not in result.output
        lines = [x for x in result.stderr.strip().splitlines() if x]
        assert lines and all(x.startswith(str(task)) for x in lines), result.stderr
        assert not out.exists()


@pytest.mark.slow
@settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(base=st.sampled_from(BASES), data=st.data(), value=junk)
def test_one_mangled_value(runner, tmp_path, base, data, value):
    path = data.draw(st.sampled_from(list(_paths(base))))
    if path and data.draw(st.booleans()):
        mangled = _delete(base, path)  # a missing key or list item
    else:
        mangled = _replace(base, path, value)
    _check(runner, tmp_path, yaml.safe_dump(mangled, allow_unicode=True).encode())


@pytest.mark.slow
@settings(
    max_examples=EXAMPLES // 3,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(raw=st.binary(max_size=200))
def test_binary_junk(runner, tmp_path, raw):
    _check(runner, tmp_path, raw)


SPATIAL_BASES = [yaml.safe_load(p.read_text()) for p in SPATIAL]


@pytest.mark.slow
@settings(
    max_examples=EXAMPLES // 2,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(base=st.sampled_from(SPATIAL_BASES), data=st.data(), value=junk)
def test_one_mangled_value_in_a_hand_task(runner, tmp_path, base, data, value):
    """Hand tasks, mangled, through `validate` (a full synth takes seconds): either valid
    or one error line per problem naming the file, exit 2, never a traceback."""
    path = data.draw(st.sampled_from(list(_paths(base))))
    if path and data.draw(st.booleans()):
        mangled = _delete(base, path)
    else:
        mangled = _replace(base, path, value)
    folder = Path(tempfile.mkdtemp(dir=tmp_path))
    task = folder / "hand.yaml"
    task.write_bytes(yaml.safe_dump(mangled, allow_unicode=True).encode())
    result = runner.invoke(app, ["validate", str(task)])
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(
        result.exception
    )
    assert result.exit_code in (0, 2), result.output
    if result.exit_code == 2:
        lines = [x for x in result.stderr.strip().splitlines() if x]
        assert lines and all(x.startswith(str(task)) for x in lines), result.stderr
