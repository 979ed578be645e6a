"""Renders of the hand closed on its objects (issue "Spatial synthesis", scope 6; thesis
Fig. 37-39): for each grasp type, the palm, the three fingers each at its simulated
first-contact configuration, and spheres of the grasp's smallest, middle and largest size."""

from __future__ import annotations

import math

import numpy as np

from shapecli.mechanisms.base import apply

__all__ = ["grasp_renders"]


def _rz(phi: float) -> np.ndarray:
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def grasp_renders(task, design) -> dict:
    """{family name: matplotlib Figure}, one panel per shown sphere."""
    from shapecli.plot import _pyplot

    plt = _pyplot()
    verts, faces = design.surface.mesh(13, 41)
    palm_r = float(design.hand["palm_radius"])
    out = {}
    for fam in dict.fromkeys(c.family for c in design.first_contact):
        mine = [c for c in design.first_contact if c.family == fam]
        picks = [mine[0], mine[len(mine) // 2], mine[-1]]
        fig = plt.figure(figsize=(13, 4.6), constrained_layout=True)
        for j, check in enumerate(picks):
            ax = fig.add_subplot(1, 3, j + 1, projection="3d")
            a = np.linspace(0, 2 * math.pi, 60)
            ax.plot(palm_r * np.cos(a), palm_r * np.sin(a), 0 * a, color="0.4")
            if math.isfinite(check.t):
                moved = apply(task.mechanism.pose(check.t), verts)
                for k in range(int(design.hand.get("fingers", 3))):
                    finger = moved @ _rz(2 * math.pi * k / 3).T
                    ax.plot_trisurf(
                        finger[:, 0],
                        finger[:, 1],
                        finger[:, 2],
                        triangles=faces,
                        color=("tab:blue", "tab:orange", "tab:green")[k],
                        alpha=0.8,
                        lw=0,
                    )
            u, v = np.meshgrid(np.linspace(0, 2 * math.pi, 30), np.linspace(0, math.pi, 15))
            c, r = check.centre, check.radius
            ax.plot_wireframe(
                c[0] + r * np.cos(u) * np.sin(v),
                c[1] + r * np.sin(u) * np.sin(v),
                c[2] + r * np.cos(v),
                color="0.5",
                lw=0.4,
            )
            ax.scatter(*check.point, color="k", s=12)
            span = max(palm_r, 3.0)
            ax.set_xlim(-span, span)
            ax.set_ylim(-span, span)
            ax.set_zlim(-0.5, 2 * span - 0.5)
            ax.set_box_aspect((1, 1, 1))
            status = "OK" if check.ok else "FAIL"
            ax.set_title(f"{check.grasp}, r = {r:.4g} {design.units}: {status}", fontsize=9)
        fig.suptitle(f"{task.name}: {fam} (fingers at their simulated first contact)")
        out[fam] = fig
    return out
