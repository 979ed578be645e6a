"""The physics check's picture (`shapecli simulate`): per target,
each object's settled contact error and how many of its tests held, against its size
(a disk's radius; an outline's or a mesh object's size, its farthest vertex from its
centroid), and for a design of outline objects the user's outline at its planned grasp,
with the planned and the settled contacts; beside MuJoCo's tests held, the holding
analysis's (design.json ``checks.hold``). Drawn from simulation.json's rows alone."""

from __future__ import annotations

from shapecli.plot._mpl import figure_bytes, pyplot

__all__ = ["simulation_figure"]

_MARKERS = "osD^v<>p*h"


def simulation_figure(result: dict, units: str) -> bytes:
    """PNG: left, where each object settled against its plan (settled contact error, % of
    its radius; with a placement offset, its settled centre's offset too); right, the
    tests it held (gravity in six directions, pushes in four), success filled, and as x
    how many the design's holding analysis says it holds."""
    from matplotlib.ticker import MaxNLocator

    plt = pyplot()
    rows = [r for r in result["objects"] if r.get("radius") is not None]
    outlines = [r for r in rows if r.get("outline") is not None]
    if outlines:
        fig, (left, right, grasp) = plt.subplots(1, 3, figsize=(15, 4))
        _outline_panel(grasp, outlines, units)
    else:
        fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    targets = list(dict.fromkeys(r["target"] for r in rows))
    for k, target in enumerate(targets):
        mine = [r for r in rows if r["target"] == target]
        marker = _MARKERS[k % len(_MARKERS)]
        for ax, value in ((left, _contact_error), (right, _held)):
            for success in (True, False):
                pick = [r for r in mine if r["success"] == success and value(r) is not None]
                if not pick:
                    continue
                ax.scatter(
                    [r["radius"] for r in pick],
                    [value(r) for r in pick],
                    marker=marker,
                    s=28,
                    facecolors=f"C{k}" if success else "none",
                    edgecolors=f"C{k}" if success else "C3",
                    label=f"{target} ({'held' if success else 'not held'})",
                )
        analysed = [r for r in mine if r.get("analysis") is not None]
        if analysed:
            right.scatter(
                [r["radius"] for r in analysed],
                [_analysis_held(r) for r in analysed],
                marker="x",
                s=22,
                color="0.2",
                linewidths=0.8,
                label="holding analysis" if k == 0 else None,
            )
        offsets = [r for r in mine if r.get("settled_offset") is not None]
        if result["summary"].get("offset") and offsets:
            left.plot(
                [r["radius"] for r in offsets],
                [100 * r["settled_offset"] for r in offsets],
                ls=":",
                color=f"C{k}",
                label=f"{target}: settled centre off plan",
            )
    left.axhline(2.0, color="0.5", lw=0.8, ls="--")
    size = "size" if outlines or any(r.get("mesh") for r in rows) else "radius"
    left.set_xlabel(f"object {size} ({units})")
    left.set_ylabel(f"settled contact error (% of {size})")
    left.set_title("where the grasp settles (dashed: 2 %)", fontsize=10)
    right.set_xlabel(f"object {size} ({units})")
    right.set_ylabel("tests held (of gravity x 6 + pushes)")
    compared = any(r.get("analysis") is not None for r in rows)
    right.set_title(
        "which grasps hold" + (" (x: the holding analysis says)" if compared else ""), fontsize=10
    )
    most = max((len(r["gravity"]) + len(r["pushes"]) for r in rows), default=10) or 10
    right.set_ylim(-0.5, most + 0.5)
    right.yaxis.set_major_locator(MaxNLocator(integer=True))
    left.set_ylim(bottom=0.0)
    for ax in (left, right):
        ax.grid(True, alpha=0.25)
    if rows:
        left.legend(fontsize=7, loc="best")
    if compared:
        right.legend(fontsize=7, loc="best")
    summary = result["summary"]
    settings = summary["settings"]
    motor = (
        f"stall torque {settings['stall_torque']:g} N m"
        if "stall_torque" in settings
        else f"grip {settings['grip_force']:g} N"
    )
    fig.suptitle(
        f"{summary['success']} of {summary['objects']} objects held in every test "
        f"(friction {summary['friction']:g}, {motor})",
        fontsize=11,
    )
    fig.tight_layout()
    return figure_bytes(fig, "png", dpi=110)


def _contact_error(row: dict):
    error = row.get("settled_contact_error")
    return None if error is None else 100.0 * error


def _held(row: dict) -> int:
    tests = [*row["gravity"].values(), *row["pushes"].values()]
    return sum(bool(t["held"]) for t in tests)


def _analysis_held(row: dict) -> int:
    """The tests the holding analysis says the object holds (the row's own tests)."""
    said = row["analysis"]
    return sum(
        bool(said[key].get(d, False)) for key in ("gravity", "pushes") for d in row.get(key, {})
    )


def _outline_panel(ax, rows: list[dict], units: str) -> None:
    """One outline object at its planned grasp (the first not held in every test, else
    the one settled farthest from the plan): its polygon, the planned contacts (crosses)
    and the settled ones (dots)."""
    import matplotlib.patches as mpatches

    failed = [r for r in rows if not r["success"]]
    row = failed[0] if failed else max(rows, key=lambda r: _contact_error(r) or 0.0)
    verts = [list(map(float, v)) for v in row["outline"]["vertices"]]
    ax.add_patch(mpatches.Polygon(verts, fc="0.85", ec="0.3", lw=1.2, label=row["object"]))
    for k, p in enumerate(row["outline"]["planned"]):
        ax.plot(*p, "x", color="k", ms=8, mew=1.5, label="planned contact" if k == 0 else None)
    settled = [p for p in row["settled_contacts"] if p is not None]
    for k, p in enumerate(settled):
        ax.plot(*p, "o", color="C3", ms=5, label="settled contact" if k == 0 else None)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.25)
    ax.set_xlabel(f"x ({units})")
    ax.set_ylabel(f"y ({units})")
    verdict = "held" if row["success"] else "not held in every test"
    ax.set_title(f"the outline at its planned grasp ({verdict})", fontsize=10)
    ax.grid(True, alpha=0.25)
    ax.legend(fontsize=7, loc="best")
