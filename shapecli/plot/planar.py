"""Figures of a mechanism, its contact constraints and the synthesised shape (thesis §3-§7).

Pure functions: each returns a matplotlib Figure (Agg backend, no display); the CLI saves
them. Axes are in task units with equal aspect.

- ``motion``: slices t = const of the motion field with the motion orbits through a grid
  of points (thesis Fig. 11, 12);
- ``loci``: the loci of a subset of the contact constraints in orbit space, t = 0, with
  the propagated normals (Fig. 14, Fig. 25 top);
- ``shape``: the synthesised profile over those loci, each crossing marked where the
  constraint is met (Fig. 25 middle);
- ``contacts``: the effector moved to the configurations of a few constraints, making
  each contact (the planned point and normal marked);
- ``grasps`` (designs with grasp targets): the whole gripper closed on a few objects of
  each target, planned and simulated first contacts marked (Fig. 21, 22, 33;
  :mod:`shapecli.plot.grasps`).
"""

from __future__ import annotations

import numpy as np

from shapecli.geometry.se2 import apply, inverse_pose
from shapecli.plot._mpl import finish, pyplot
from shapecli.plot.grasps import grasps_figure
from shapecli.targets.family import locus

__all__ = ["FIGURES", "contacts_figure", "figures", "loci_figure", "motion_figure", "shape_figure"]

FIGURES = ("motion", "loci", "shape", "contacts")
# How many constraints per family a figure shows: enough to see the pattern, few enough
# that the loci stay legible.
LOCI_SHOWN = 12


def _region(task, design, margin: float = 0.25):
    pts = [design.profile_points] + [f.points for f in design.families]
    mech = task.mechanism
    for name in ("center", "crank_pivot", "rocker_pivot", "origin"):
        if hasattr(mech, name):
            pts.append(np.atleast_2d(getattr(mech, name)))
    allp = np.concatenate(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    pad = margin * max(float(np.max(hi - lo)), 1e-9)
    return lo - pad, hi + pad


def _t_label(task, t: float) -> str:
    return f"{np.degrees(t):.0f} deg" if task.mechanism.angular else f"{t:.3g}"


def _pivots(ax, task) -> None:
    mech = task.mechanism
    for name in ("center", "crank_pivot", "rocker_pivot", "origin"):
        if hasattr(mech, name):
            x, y = getattr(mech, name)
            ax.plot(
                x, y, marker="o", color="0.3", ms=6, ls="none", label=f"{name.replace('_', ' ')}"
            )


def motion_figure(task, design):
    """Motion field slices and orbits at three configurations (thesis Fig. 11-12)."""
    plt = pyplot()
    mech = task.mechanism
    lo, hi = _region(task, design)
    t_min, t_max = mech.travel
    slices = [t_min + f * (t_max - t_min) for f in (0.25, 0.5, 0.75)]
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.2), constrained_layout=True)
    xs = np.linspace(lo[0], hi[0], 17)
    ys = np.linspace(lo[1], hi[1], 17)
    grid = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
    seeds = np.stack(np.meshgrid(xs[1::4], ys[1::4]), -1).reshape(-1, 2)
    ts = np.linspace(t_min, t_max, 200)
    for ax, t0 in zip(axes, slices, strict=True):
        v = mech.velocity(grid, np.full(len(grid), t0))
        speed = np.linalg.norm(v, axis=1)
        unit = v / np.maximum(speed, 1e-300)[:, None]
        q = ax.quiver(
            grid[:, 0],
            grid[:, 1],
            unit[:, 0],
            unit[:, 1],
            speed,
            cmap="viridis",
            angles="xy",
            pivot="mid",
            width=0.003,
        )
        # orbit of the particle at seed p at t0: A(t) A(t0)^-1 p
        T = mech.pose(ts) @ inverse_pose(mech.pose(t0))
        orbits = apply(T[None], seeds[:, None, :])
        for k, orbit in enumerate(orbits):
            ax.plot(
                orbit[:, 0],
                orbit[:, 1],
                color="tab:red",
                lw=0.8,
                alpha=0.7,
                label="motion orbits" if k == 0 else None,
            )
        _pivots(ax, task)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        finish(ax, task, f"motion field at t = {_t_label(task, t0)}")
        ax.legend(loc="upper right", fontsize=7)
    fig.colorbar(q, ax=axes, shrink=0.8, label=f"speed ({task.units} per unit t)")
    fig.suptitle(f"{task.name}: {mech.kind} mechanism, motion field and orbits", fontsize=12)
    return fig


def _shown(family) -> np.ndarray:
    return np.unique(np.linspace(0, len(family.l) - 1, min(LOCI_SHOWN, len(family.l))).astype(int))


def _draw_loci(ax, task, design) -> None:
    mech = task.mechanism
    ts = np.linspace(*mech.travel, 300)
    lo, hi = _region(task, design)
    scale = 0.03 * float(np.max(hi - lo))
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown"]
    for f_i, fam in enumerate(design.families):
        color = colors[f_i % len(colors)]
        idx = _shown(fam)
        q, n0 = locus(mech, fam.points[idx], fam.normals[idx], ts)
        for j in range(len(idx)):
            ax.plot(
                q[j, :, 0],
                q[j, :, 1],
                color=color,
                lw=0.8,
                alpha=0.6,
                label=f"loci of '{fam.name}'" if j == 0 else None,
            )
            every = slice(None, None, 30)
            ax.quiver(
                q[j, every, 0],
                q[j, every, 1],
                n0[j, every, 0],
                n0[j, every, 1],
                color=color,
                angles="xy",
                scale_units="xy",
                scale=1 / scale,
                width=0.002,
                alpha=0.6,
            )
        ax.plot(
            fam.points[:, 0],
            fam.points[:, 1],
            color=color,
            lw=2.5,
            alpha=0.35,
            label=f"contact points of '{fam.name}' (workspace)",
        )


def loci_figure(task, design):
    """Loci of the contact constraints in orbit space (thesis Fig. 14, Fig. 25 top)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 7), constrained_layout=True)
    _draw_loci(ax, task, design)
    _pivots(ax, task)
    finish(
        ax,
        task,
        f"{task.name}: loci of the contact constraints at t = 0 (arrows: propagated normals)",
    )
    ax.legend(loc="best", fontsize=8)
    return fig


def shape_figure(task, design):
    """The synthesised profile over the loci, constraints met at the marked points."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 7), constrained_layout=True)
    _draw_loci(ax, task, design)
    prof = design.profile_points
    ax.plot(prof[:, 0], prof[:, 1], color="black", lw=2.0, label="synthesised profile (t = 0)")
    for fam in design.families:
        idx = _shown(fam)
        ax.plot(
            fam.shape[idx, 0],
            fam.shape[idx, 1],
            "o",
            color="black",
            ms=4,
            mfc="white",
            label=f"where '{fam.name}' constraints are met",
        )
    _pivots(ax, task)
    status = "verified" if design.passed else "FAILS its check"
    finish(
        ax,
        task,
        f"{task.name}: shape over the loci ({status}, max normal error "
        f"{design.max_normal_error_deg:.1e} deg)",
    )
    ax.legend(loc="best", fontsize=8)
    return fig


def contacts_figure(task, design):
    """The effector moved to the configurations of five constraints, making each contact."""
    plt = pyplot()
    mech = task.mechanism
    fig, ax = plt.subplots(figsize=(8, 7), constrained_layout=True)
    cmap = plt.get_cmap("plasma")
    prof = design.profile_points
    ax.plot(prof[:, 0], prof[:, 1], color="0.6", lw=1.5, ls="--", label="profile at t = 0")
    picks = [
        (fam, i)
        for fam in design.families
        for i in np.unique(np.linspace(0, len(fam.l) - 1, 5).astype(int))
    ]
    lo, hi = _region(task, design)
    arrow = 0.06 * float(np.max(hi - lo))
    for k, (fam, i) in enumerate(picks):
        color = cmap(k / max(len(picks) - 1, 1))
        moved = apply(mech.pose(fam.t[i]), prof)
        ax.plot(
            moved[:, 0],
            moved[:, 1],
            color=color,
            lw=1.5,
            label=f"'{fam.name}' #{i} at t = {_t_label(task, fam.t[i])}",
        )
        p, n = fam.points[i], fam.normals[i]
        wall = p + np.outer([-1.0, 1.0], arrow * np.array([-n[1], n[0]]))
        ax.plot(
            wall[:, 0],
            wall[:, 1],
            color="0.35",
            lw=2.5,
            alpha=0.5,
            label="the object's surface at the contact" if k == 0 else None,
        )
        ax.plot(*p, "o", color=color, ms=5)
        ax.annotate(
            "", xy=p + arrow * n, xytext=p, arrowprops=dict(arrowstyle="->", color=color, lw=1.2)
        )
    _pivots(ax, task)
    finish(ax, task, f"{task.name}: the effector making its contacts (arrows: planned normals)")
    ax.legend(loc="best", fontsize=7)
    return fig


def figures(task, design, which=None) -> dict:
    """Build the named figures (default: all, ``grasps`` only for a design with targets);
    returns {name: matplotlib Figure}."""

    table = {
        "motion": motion_figure,
        "loci": loci_figure,
        "shape": shape_figure,
        "contacts": contacts_figure,
        "grasps": grasps_figure,
    }
    if which is None:
        which = FIGURES + (("grasps",) if design.first_contact else ())
    return {name: table[name](task, design) for name in which}
