"""The command group: ``shapecli --help`` lists every command without importing it (nor
numpy), and each listed line is the command's own first line of help."""

import inspect
import subprocess
import sys

import typer

from shapecli.cli import app
from shapecli.cli.root import COMMANDS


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
