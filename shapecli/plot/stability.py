"""The grasp-energy figure of the stability study (thesis §7.2, Fig. 26), with the MuJoCo
measurements beside it where they were made."""

from __future__ import annotations

import numpy as np

from shapecli.plot._mpl import pyplot

__all__ = ["stability_figure"]


def stability_figure(task, result, simulation: dict | None = None):
    """U(x) of the designed and the straight fingers (thesis Fig. 26); with a simulation
    (`stability --simulate`), beside it the restoring force eq. 16 predicts (-dU/dx)
    against the one simulated at each displacement, and the share of the displacement
    the fingers removed once the disk was let go."""
    plt = pyplot()
    curves = (result.designed, result.straight)
    if simulation is None:
        fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    else:
        fig, (ax, force, back) = plt.subplots(1, 3, figsize=(15, 4.5), constrained_layout=True)
    for c, style in zip(curves, ("-", "--"), strict=True):
        ax.plot(c.x, c.energy, style, lw=2, label=f"{c.label} (U''(0) = {c.curvature():.2f})")
    ax.set_xlabel("disk position x (palm radius = 1)")
    ax.set_ylabel("grasp energy U, zeroed at its minimum")
    ax.set_title(f"{task.name}: grasp energy of eq. (16), {task.kind} fingers")
    ax.grid(True, alpha=0.3)
    ax.legend()
    if simulation is None:
        return fig
    sweep = simulation["sweep"]
    xs = [run["x0"] for run in sweep]
    for k, (c, label) in enumerate(zip(curves, ("designed", "straight"), strict=True)):
        inside = (c.x >= 0) & (c.x <= max(xs) * 1.1)
        slope = np.gradient(c.energy, c.x)[inside]
        style = "-" if k == 0 else "--"
        force.plot(c.x[inside], slope, style, color=f"C{k}", label=f"{label}: eq. 16, -dU/dx")
        force.plot(
            xs,
            [run[label]["restoring_force"] for run in sweep],
            "o",
            color=f"C{k}",
            label=f"{label}: MuJoCo",
        )
        back.plot(
            xs, [run[label]["recentring"] for run in sweep], "o" + style, color=f"C{k}", label=label
        )
    force.set_xlabel("disk displaced by x")
    force.set_ylabel("force pushing it back (tau_m per unit)")
    force.set_title("restoring force: eq. 16 against MuJoCo", fontsize=10)
    back.set_xlabel("disk displaced by x, then let go")
    back.set_ylabel(f"share of x removed after {simulation['hold_s']:g} s")
    back.set_title("recentring (frictionless)", fontsize=10)
    for a in (force, back):
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    return fig
