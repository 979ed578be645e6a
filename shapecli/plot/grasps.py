"""The gripper closed on its objects (thesis Fig. 21, 22, 33): planned and simulated contacts.

For a few object instances of every target (spread over its range, from the first-contact
check), each panel shows the palm, the object, finger 0 closed to its simulated first
contact and finger 1 (the mirror image) closed to its own, with the planned contacts as
crosses and the simulated ones as dots, and the effector's normals at them.
"""

from __future__ import annotations

import math

import numpy as np

from shapecli.errors import ShapeError
from shapecli.geometry.part import build_part
from shapecli.geometry.se2 import apply
from shapecli.plot._mpl import finish, pyplot
from shapecli.targets.objects import Crack, Disk, Outline, mirror_point

__all__ = ["PANELS_PER_TARGET", "finger_outline", "grasps_figure"]

# Objects shown per target: the ends of its range and two between.
PANELS_PER_TARGET = 4


def finger_outline(task, design) -> list[np.ndarray]:
    """Finger 0's outline at t = 0: the exported part's contours, or the working profile
    when the part cannot be built with the task's part settings."""

    points, normals = design.profile_points, design.profile_normals
    joint = np.asarray(task.mechanism_spec.center) if task.mechanism.kind == "revolute" else None
    try:
        part = build_part(
            points, normals, task.export.part, joint, float(np.max(np.ptp(points, 0)))
        )
        return [np.vstack([p, p[:1]]) for p in part.polygons]
    except ShapeError:
        return [points]


def _pick(checks, per_target: int):
    """A few finger-0 checks per target, spread over each family's objects."""
    out = []
    targets = dict.fromkeys(c.instance.target for c in checks)
    for target in targets:
        families = dict.fromkeys(c.instance.family for c in checks if c.instance.target == target)
        share = max(1, per_target // len(families))
        for fam in families:
            mine = [c for c in checks if c.instance.family == fam and c.instance.finger == 0]
            idx = np.unique(np.linspace(0, len(mine) - 1, share).round().astype(int))
            out += [mine[i] for i in idx]
    return out


def _draw_object(ax, shape, lim) -> None:
    import matplotlib.patches as mpatches

    if isinstance(shape, Disk):
        ax.add_patch(
            mpatches.Circle(shape.center, shape.radius, fc="0.85", ec="0.3", lw=1.2, zorder=1)
        )
    elif isinstance(shape, Outline):
        ax.add_patch(mpatches.Polygon(shape.vertices, fc="0.85", ec="0.3", lw=1.2, zorder=1))
    elif isinstance(shape, Crack):
        (w0, w1), (m0, m1) = shape.walls()
        for w, m in ((w0, m0), (w1, m1)):
            d = np.array([-m[1], m[0]])
            big = 2.0 * lim
            quad = np.array(
                [w - big * d, w + big * d, w + big * d - big * m, w - big * d - big * m]
            )
            ax.add_patch(mpatches.Polygon(quad, fc="0.85", ec="0.3", lw=1.2, zorder=1))


def grasps_figure(task, design):
    """The gripper closed on a few objects of every target (see the module notes)."""

    plt = pyplot()
    chosen = _pick(design.first_contact, PANELS_PER_TARGET)
    by_key = {}
    for c in design.first_contact:
        by_key[(c.instance.family, c.instance.parameter, c.instance.finger)] = c
    cols = min(4, len(chosen))
    rows = math.ceil(len(chosen) / cols)
    fig, axes = plt.subplots(
        rows, cols, figsize=(4.2 * cols, 4.4 * rows), squeeze=False, constrained_layout=True
    )
    outline = finger_outline(task, design)
    gripper = design.gripper or {}
    axis_x = float(gripper.get("axis_x", 0.0))
    palm = gripper.get("palm")
    mech = task.mechanism
    lo = np.min([np.min(o, 0) for o in outline], 0)
    hi = np.max([np.max(o, 0) for o in outline], 0)
    for ax in axes.flat[len(chosen) :]:
        ax.set_visible(False)
    for ax, c0 in zip(axes.flat, chosen, strict=False):
        shape = c0.instance.shape
        c1 = by_key.get((c0.instance.family, c0.instance.parameter, 1))
        pts = [lo, hi, mirror_point(lo, axis_x), mirror_point(hi, axis_x)]
        if isinstance(shape, Disk):
            pts += [shape.center - shape.radius, shape.center + shape.radius]
        elif isinstance(shape, Outline):
            pts += [shape.vertices.min(axis=0), shape.vertices.max(axis=0)]
        span = np.ptp(np.array(pts), axis=0).max()
        _draw_object(ax, shape, span)
        if palm:
            half = palm.get("half_width") or span
            h = float(palm.get("height", 0.0))
            th = float(palm.get("thickness", 0.05 * span))
            ax.fill_between(
                [axis_x - half, axis_x + half], h - th, h, color="0.55", zorder=1, label="palm"
            )
        for check, color in ((c0, "tab:blue"), (c1, "tab:orange")):
            if check is None or not math.isfinite(check.t):
                continue
            A = mech.pose(check.t)
            for k, o in enumerate(outline):
                moved = apply(A, o)
                if check.instance.finger == 1:
                    moved = mirror_point(moved, axis_x)
                ax.fill(moved[:, 0], moved[:, 1], color=color, alpha=0.35, zorder=2)
                ax.plot(
                    moved[:, 0],
                    moved[:, 1],
                    color=color,
                    lw=1.0,
                    zorder=3,
                    label=f"finger {check.instance.finger} at t = "
                    + (f"{math.degrees(check.t):.1f} deg" if mech.angular else f"{check.t:.3g}")
                    if k == 0
                    else None,
                )
            arrow = 0.12 * span
            pp, pn = check.instance.planned_point, check.instance.planned_normal
            ax.plot(*pp, "x", color="k", ms=8, mew=1.5, zorder=5)
            ax.annotate(
                "", xy=pp + arrow * pn, xytext=pp, arrowprops=dict(arrowstyle="->", color="k")
            )
            ax.plot(*check.point, "o", color=color, ms=4, zorder=6)
        status = "OK" if c0.ok and (c1 is None or c1.ok) else "FAIL"
        finish(ax, task, f"{shape.describe()}: {status}")
        ax.legend(loc="lower left", fontsize=6)
    fig.suptitle(
        f"{task.name}: the gripper closed on its objects (x: planned contacts and normals, "
        "dots: simulated first contacts)",
        fontsize=11,
    )
    return fig
