"""The grasp-energy figure of the stability study (thesis §7.2, Fig. 26)."""

from __future__ import annotations

from shapecli.plot._mpl import pyplot

__all__ = ["stability_figure"]


def stability_figure(task, result):
    """U(x) of the designed and the straight fingers (thesis Fig. 26)."""

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    for c, style in zip((result.designed, result.straight), ("-", "--"), strict=True):
        ax.plot(c.x, c.energy, style, lw=2, label=f"{c.label} (U''(0) = {c.curvature():.2f})")
    ax.set_xlabel("disk position x (palm radius = 1)")
    ax.set_ylabel("grasp energy U, zeroed at its minimum")
    ax.set_title(f"{task.name}: grasp energy of eq. (16), {task.kind} fingers")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return fig
