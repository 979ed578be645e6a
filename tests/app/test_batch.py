"""Batch runs (app/batch.py): a sweep's text parsed."""

from shapecli.app.batch import parse_sweep


def test_parse_sweep():
    path, values = parse_sweep("mechanism.center[0]=-5:5:3")
    assert path == ("mechanism", "center", 0) and values == [-5.0, 0.0, 5.0]
