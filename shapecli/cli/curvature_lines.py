"""The report's curvature lines (thesis §9.2): a hand surface's and a planar design's
tightest bends with the task's min_radius, and the bounded grasps' (targets') curvature at
their planned contacts."""

from __future__ import annotations

__all__ = ["contact_curvature_lines", "curvature_line", "planar_curvature_lines"]


def curvature_line(curvature, u: str, min_radius: float | None = None) -> str:
    """The working surface's tightest bends (:class:`shapecli.checks.curvature.
    SurfaceCurvature`): a cutter or a nozzle of a larger radius cannot make the concave
    one (thesis §9.2's curvature); with ``min_radius``, its verdict."""
    c = curvature

    def at(radius, where):
        if where is None:
            return "none"
        return f"{radius:.3g} {u} at y {where[0]:.3g}, z {where[1]:.3g} {u}"

    line = (
        f"  curvature: smallest radius convex towards the objects "
        f"{at(c.convex_radius, c.convex_at)}, concave {at(c.concave_radius, c.concave_at)}"
    )
    if min_radius is not None:
        line += f"; min_radius {min_radius:.4g} {u}: " + (
            "FAIL" if c.too_tight(min_radius) else "OK"
        )
    return line


def planar_curvature_lines(curvature, u: str) -> list[str]:
    """A planar design's tightest bends (:class:`shapecli.checks.profile_curvature.
    PlanarCurvature`): the working profile's and the part outline's, convex and concave;
    a tool of a larger radius cannot make the concave ones (thesis §9.2's curvature)."""

    def at(b):
        return "none" if b.at is None else f"{b.radius:.4g} {u} {b.where(u)}"

    p = curvature.profile
    lines = [
        f"  curvature: working profile's smallest radius convex towards the objects "
        f"{at(p.convex)}, concave {at(p.concave)}"
    ]
    o = curvature.outline
    if o is not None:
        lines.append(
            f"    part outline (besides the working edge, corners apart): convex "
            f"{at(o.convex)}, concave {at(o.concave)}; {o.convex_corners} outside and "
            f"{len(o.concave_corners)} inside corners"
        )
    if curvature.min_radius is not None:
        verdict = "OK" if curvature.passed else "FAIL"
        lines.append(f"    min_radius {curvature.min_radius:.4g} {u}: {verdict}")
    return lines


def contact_curvature_lines(bends: list, u: str) -> list[str]:
    """Per bounded sphere grasp or disk target (:mod:`shapecli.checks.contact_curvature`):
    how hollow the finger is at its sampled objects' planned contacts, against the bound."""
    lines = []
    for family in dict.fromkeys(b.family for b in bends):
        mine = [b for b in bends if b.family == family]
        if mine[0].max_rel is not None:
            worst = max(mine, key=lambda b: b.rel)
            over = sum(b.over_bound for b in mine)
            lines.append(
                f"    {family}: the finger's hollow curvature at the planned contacts up to "
                f"{worst.rel:.3g} of the {worst.kind}'s (r = {worst.radius:.4g} {u}, at "
                f"{worst.where(u)}; bound {worst.max_rel:g}): "
                + (f"{over} of {len(mine)} over it" if over else f"{len(mine)} within it")
            )
        if mine[0].equals is not None:
            worst = max(mine, key=lambda b: b.miss)
            off = sum(b.off_exact for b in mine)
            lines.append(
                f"    {family}: the finger's hollow curvature at the planned contacts "
                f"{min(b.hollow for b in mine):.4g}..{max(b.hollow for b in mine):.4g} /{u} "
                f"(asked {worst.equals:g} /{u}; off by up to {worst.miss:.3g} of the "
                f"{worst.kind}'s at r = {worst.radius:.4g} {u}): "
                + (f"{off} of {len(mine)} off it" if off else f"{len(mine)} within it")
            )
    return lines
