"""The shapecli command line: one module per command, all report tables in
:mod:`shapecli.cli.tables`; the only layer that prints or chooses exit codes.

Exit codes: 0 success; 1 the design was made but fails its checks; 2 the task cannot be
used (bad file, bad values, or constraints no shape can meet), nothing written.

Each command's module is imported when the command runs (:mod:`shapecli.cli.root`).
"""

from shapecli.cli.root import EXIT_BAD_INPUT, EXIT_CHECK_FAILED, app

__all__ = ["EXIT_BAD_INPUT", "EXIT_CHECK_FAILED", "app", "main"]


def main() -> None:
    """The ``shapecli`` console script."""
    app()
