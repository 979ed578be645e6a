"""What a worker process of shapecli's pools does first: leave Ctrl-C to the parent, which
lets running tasks finish and keeps what they made (batch, the design search, a hand's run)."""

from __future__ import annotations

import signal

__all__ = ["ignore_sigint"]


def ignore_sigint() -> None:
    """Pool workers leave Ctrl-C to the parent, which lets running tasks finish."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
