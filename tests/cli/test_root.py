"""The command group: ``shapecli --help`` lists every command without importing it (nor
numpy), and each listed line is the command's own first line of help."""

import inspect
import subprocess
import sys

import typer

from shapecli.cli import app
from shapecli.cli.root import COMMANDS
from tests.helpers import TASKS


def test_the_help_listing_loads_no_command_module():
    code = (
        "import sys\n"
        "from typer.testing import CliRunner\n"
        "from shapecli.cli import app\n"
        "result = CliRunner().invoke(app, ['--help'])\n"
        "assert result.exit_code == 0, result.output\n"
        "loaded = sorted(m for m in sys.modules if m.startswith(('numpy', 'shapecli.cli.')))\n"
        "print(' '.join(loaded))\n"
        "print(result.output)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded, listing = out.stdout.split("\n", 1)
    assert loaded.split() == ["shapecli.cli.root"]
    for name in COMMANDS:
        assert f" {name} " in listing


def test_each_listed_line_is_the_commands_own_help(runner):
    group = typer.main.get_command(app)
    for name, (_, line) in COMMANDS.items():
        command = group.get_command(None, name)
        assert command is not None and command.name == name
        own = inspect.cleandoc(command.help or "").replace("\n", " ")
        assert own.startswith(line), name
    assert runner.invoke(app, ["nosuch"]).exit_code == 2


def test_validate_loads_no_solver_nor_scipy_interpolate():
    """``shapecli validate`` of a task whose polylines are lines: no spline library (scipy's
    interpolate, ~0.2 s) and none of the solvers' modules (``shapecli.synth``'s names load
    on first use), so it starts within bench.py's 0.5 s."""
    code = (
        "import sys\n"
        "from typer.testing import CliRunner\n"
        "from shapecli.cli import app\n"
        f"result = CliRunner().invoke(app, ['validate', {str(TASKS / 'climbing_cam.yaml')!r}])\n"
        "assert result.exit_code == 0, result.output\n"
        "heavy = ('scipy.interpolate', 'shapecli.synth.ode', 'shapecli.synth.hand', "
        "'shapecli.synth.planar', 'shapecli.synth.field')\n"
        "print(' '.join(sorted(m for m in sys.modules if m in heavy)))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == []
