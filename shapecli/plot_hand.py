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


def _draw_object(ax, check, turn: np.ndarray) -> None:
    """A wireframe of the checked object in W (``turn``: finger frame -> W)."""
    c = turn @ check.centre
    r = check.radius
    u, v = np.meshgrid(np.linspace(0, 2 * math.pi, 30), np.linspace(0, math.pi, 15))
    if check.kind == "prism":
        half = np.array([r / 2, r / 2, c[2]])
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        pts = c + corners * half
        for i in range(8):
            for j in range(i + 1, 8):
                if np.sum(corners[i] != corners[j]) == 1:
                    ax.plot(*pts[[i, j]].T, color="0.4", lw=0.8)
        return
    if check.axis is not None:  # an upright cylinder, drawn over the finger's height
        z = np.linspace(0.0, 2.0 * c[2], 15)
        U, Z = np.meshgrid(np.linspace(0, 2 * math.pi, 30), z)
        ax.plot_wireframe(c[0] + r * np.cos(U), c[1] + r * np.sin(U), Z, color="0.5", lw=0.4)
        return
    ax.plot_wireframe(
        c[0] + r * np.cos(u) * np.sin(v),
        c[1] + r * np.sin(u) * np.sin(v),
        c[2] + r * np.cos(v),
        color="0.5",
        lw=0.4,
    )


def grasp_renders(task, design) -> dict:
    """{family name: matplotlib Figure}, one panel per shown object: the smallest, middle
    and largest of each grasp (a pinch: one figure, fingers 1 and 2 at the pinch and
    finger 0 where it first touches the prism, or open)."""
    from shapecli.plot import _pyplot

    plt = _pyplot()
    verts, faces = design.surface.mesh(13, 41)
    palm_r = float(design.hand["palm_radius"])
    fingers = int(design.hand.get("fingers", 3))
    out = {}
    for fam in dict.fromkeys(c.family for c in design.first_contact):
        mine = [c for c in design.first_contact if c.family == fam]
        if mine[0].extra.get("finger") == 2:
            continue  # the pinch's mirror strip: drawn with finger 1's
        picks = [mine[0], mine[len(mine) // 2], mine[-1]]
        fig = plt.figure(figsize=(13, 4.6), constrained_layout=True)
        for j, check in enumerate(picks):
            ax = fig.add_subplot(1, 3, j + 1, projection="3d")
            a = np.linspace(0, 2 * math.pi, 60)
            ax.plot(palm_r * np.cos(a), palm_r * np.sin(a), 0 * a, color="0.4")
            made_by = check.extra.get("finger", 0)
            for k in range(fingers):
                t = check.t
                if made_by and k == 0:  # a pinch: finger 0 closes on its own
                    f0 = check.extra.get("finger0")
                    t = math.radians(f0["t_deg"]) if f0 else task.mechanism.travel[0]
                if not math.isfinite(t):
                    continue
                moved = apply(task.mechanism.pose(t), verts)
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
            turn = _rz(2 * math.pi * made_by / 3)
            _draw_object(ax, check, turn)
            if math.isfinite(check.t):
                ax.scatter(*(turn @ check.point), color="k", s=12)
            span = max(palm_r, 3.0)
            ax.set_xlim(-span, span)
            ax.set_ylim(-span, span)
            ax.set_zlim(-0.5, 2 * span - 0.5)
            ax.set_box_aspect((1, 1, 1))
            status = "OK" if check.ok else "FAIL"
            size = "side" if check.kind == "prism" else "r"
            ax.set_title(
                f"{check.grasp}, {size} = {check.radius:.4g} {design.units}: {status}", fontsize=9
            )
        name = fam.rsplit(".finger", 1)[0] if made_by else fam
        fig.suptitle(f"{task.name}: {name} (fingers at their simulated first contact)")
        out[name] = fig
    return out
