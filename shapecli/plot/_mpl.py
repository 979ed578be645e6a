"""The matplotlib helpers every figure module shares: a headless pyplot, a figure's bytes,
the planar axes' common finish."""

from __future__ import annotations

import io

__all__ = ["finish", "figure_bytes", "pyplot"]


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def figure_bytes(fig, kind: str, dpi: int = 130) -> bytes:
    """A figure saved as ``kind`` (png, svg, pdf) in memory; the figure is closed after."""
    plt = pyplot()
    buffer = io.BytesIO()
    try:
        fig.savefig(buffer, format=kind, dpi=dpi)
    finally:
        plt.close(fig)  # pyplot keeps every figure alive until closed
    return buffer.getvalue()


def finish(ax, task, title: str) -> None:
    """Equal axes in the task's units, a title and a light grid (planar figures)."""
    ax.set_aspect("equal")
    ax.set_xlabel(f"x ({task.units})")
    ax.set_ylabel(f"y ({task.units})")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.25)
