"""Renders of the hand closed on its objects (issue "Spatial synthesis", scope 6; thesis
Fig. 37-39): for each grasp type, the palm, the three fingers each at its simulated
first-contact configuration, and spheres of the grasp's smallest, middle and largest size."""

from __future__ import annotations

import math

import numpy as np

from shapecli.mechanisms.base import apply
from shapecli.targets.mlab_hand import rz

__all__ = ["grasp_renders"]


def _draw_object(ax, check, turn: np.ndarray) -> None:
    """A wireframe of the checked object in W (``turn``: finger frame -> W)."""
    c = turn @ check.centre
    r = check.radius
    u, v = np.meshgrid(np.linspace(0, 2 * math.pi, 30), np.linspace(0, math.pi, 15))
    if check.kind == "prism":
        half = np.asarray(check.extra["half_sizes"])
        axes = turn @ np.asarray(check.extra["box_axes"])  # columns, in W
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        pts = c + (corners * half) @ axes.T
        for i in range(8):
            for j in range(i + 1, 8):
                if np.sum(corners[i] != corners[j]) == 1:
                    ax.plot(*pts[[i, j]].T, color="0.4", lw=0.8)
        return
    if check.axis is not None:  # a cylinder, drawn 2 units either side of its centre
        a = turn @ check.axis
        e1 = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(a, e1)
        U, S = np.meshgrid(np.linspace(0, 2 * math.pi, 30), np.linspace(-2.0, 2.0, 15))
        X = c + r * (np.cos(U)[..., None] * e1 + np.sin(U)[..., None] * e2) + S[..., None] * a
        ax.plot_wireframe(X[..., 0], X[..., 1], X[..., 2], color="0.5", lw=0.4)
        return
    ax.plot_wireframe(
        c[0] + r * np.cos(u) * np.sin(v),
        c[1] + r * np.sin(u) * np.sin(v),
        c[2] + r * np.cos(v),
        color="0.5",
        lw=0.4,
    )


def _groups(checks) -> dict:
    """{grasp name: {finger: [checks]}}: a grasp made by several fingers has a strip per
    finger ("NAME.fingerK"); the others' checks stand for every finger."""
    out: dict = {}
    for c in checks:
        base, _, k = c.family.rpartition(".finger")
        if base and k.isdigit():
            out.setdefault(base, {}).setdefault(int(k), []).append(c)
        else:
            out.setdefault(c.family, {}).setdefault(None, []).append(c)
    return out


def grasp_renders(task, design) -> dict:
    """{grasp name: matplotlib Figure}, one panel per shown object: the smallest, middle
    and largest of each grasp, every finger at its own simulated first contact (a pinch:
    fingers 1 and 2 at the pinch, finger 0 where it first touches the prism, or open)."""
    from shapecli.plot import _pyplot

    plt = _pyplot()
    verts, faces = design.surface.mesh(13, 41)
    palm_r = float(design.hand["palm_radius"])
    fingers = int(design.hand.get("fingers", 3))
    out = {}
    for name, by_finger in _groups(design.first_contact).items():
        lead_k = min(k for k in by_finger if k is not None) if None not in by_finger else None
        lead = by_finger[lead_k]
        picks = [0, len(lead) // 2, len(lead) - 1]
        fig = plt.figure(figsize=(13, 4.6), constrained_layout=True)
        for j, i in enumerate(picks):
            check = lead[i]
            ax = fig.add_subplot(1, 3, j + 1, projection="3d")
            a = np.linspace(0, 2 * math.pi, 60)
            ax.plot(palm_r * np.cos(a), palm_r * np.sin(a), 0 * a, color="0.4")
            for k in range(fingers):
                own = by_finger.get(k, by_finger.get(None))
                if own is not None:
                    t = own[i].t
                else:  # a pinch's finger 0 closes on its own
                    f0 = check.extra.get("finger0")
                    t = math.radians(f0["t_deg"]) if f0 else task.mechanism.travel[0]
                if not math.isfinite(t):
                    continue
                moved = apply(task.mechanism.pose(t), verts)
                finger = moved @ rz(2 * math.pi * k / 3).T
                ax.plot_trisurf(
                    finger[:, 0],
                    finger[:, 1],
                    finger[:, 2],
                    triangles=faces,
                    color=("tab:blue", "tab:orange", "tab:green")[k],
                    alpha=0.8,
                    lw=0,
                )
                mine = own[i] if own is not None else None
                if mine is not None and math.isfinite(mine.t):
                    ax.scatter(*(rz(2 * math.pi * k / 3) @ mine.point), color="k", s=12)
            made_by = lead_k or 0
            _draw_object(ax, check, rz(2 * math.pi * made_by / 3))
            span = 1.1 * palm_r  # a cube round the palm: the fingers and objects fit in it
            ax.set_xlim(-span, span)
            ax.set_ylim(-span, span)
            ax.set_zlim(-0.3 * span, 1.7 * span)
            ax.view_init(elev=22, azim=-60)
            ax.set_box_aspect((1, 1, 1))
            ok = all(by_finger[k][i].ok for k in by_finger)
            size = "side" if check.kind == "prism" else "r"
            ax.set_title(
                f"{check.grasp}, {size} = {check.radius:.4g} {design.units}: "
                f"{'OK' if ok else 'FAIL'}",
                fontsize=9,
            )
        fig.suptitle(f"{task.name}: {name} (fingers at their simulated first contact)")
        out[name] = fig
    return out
