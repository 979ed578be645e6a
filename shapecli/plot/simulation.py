"""The physics check's picture (`shapecli simulate`): per target,
each object's settled contact error and how many of its tests held, against its size.
Drawn from simulation.json's rows alone."""

from __future__ import annotations

from shapecli.plot._mpl import figure_bytes, pyplot

__all__ = ["simulation_figure"]

_MARKERS = "osD^v<>p*h"


def simulation_figure(result: dict, units: str) -> bytes:
    """PNG: left, where each object settled against its plan (settled contact error, % of
    its radius; with a placement offset, its settled centre's offset too); right, the
    tests it held (gravity in six directions, pushes in four), success filled."""
    from matplotlib.ticker import MaxNLocator

    plt = pyplot()
    rows = [r for r in result["objects"] if r.get("radius") is not None]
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
    left.set_xlabel(f"object radius ({units})")
    left.set_ylabel("settled contact error (% of radius)")
    left.set_title("where the grasp settles (dashed: 2 %)", fontsize=10)
    right.set_xlabel(f"object radius ({units})")
    right.set_ylabel("tests held (of gravity x 6 + pushes)")
    right.set_title("which grasps hold", fontsize=10)
    most = max((len(r["gravity"]) + len(r["pushes"]) for r in rows), default=10) or 10
    right.set_ylim(-0.5, most + 0.5)
    right.yaxis.set_major_locator(MaxNLocator(integer=True))
    left.set_ylim(bottom=0.0)
    for ax in (left, right):
        ax.grid(True, alpha=0.25)
    if rows:
        left.legend(fontsize=7, loc="best")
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
