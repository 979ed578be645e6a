"""Does the holding analysis (thesis §9.2: friction cones at the first contacts, the
motor's torque; design.json ``checks.hold``) say what MuJoCo finds? Each simulated object
is matched to the analysis's record of the same object (the same family or target, its
centre and size within ``_SAME_CENTRE_REL`` of its size) and each of its gravity and push verdicts
compared with the simulation's. Pure: the rows of simulation.json and the records of
design.json in, the comparison out."""

from __future__ import annotations

import numpy as np

__all__ = ["analysis_agreement", "matched_analysis", "why_they_differ"]

# an object's centre as the analysis records it and as the simulation places it: the same
# numbers through two routes (the hand's turned strips), within round-off of its size
_SAME_CENTRE_REL = 1e-6
_KINDS = (("gravity", "gravity"), ("push", "pushes"))


def matched_analysis(rows: list[dict], holds: list[dict]) -> list[dict | None]:
    """Per simulation row, the analysis's verdicts of the same object: ``{"gravity": {D:
    held}, "pushes": {D: held}, "epsilon": e}`` (directions as the row names them), None
    where the analysis has no record of it (an object it does not analyse, or settings
    that differ). Objects of one family may share a centre (a hand's fingertip spheres,
    its upright cylinders): the size tells them apart, the analysis's size a fixed multiple
    of the row's radius within a family (a prism's side and half side), the multiple that
    of their smallest objects (the range's end: always sampled)."""
    by_name: dict[tuple, list[dict]] = {}
    for h in holds:
        by_name.setdefault(("grasp", str(h.get("grasp"))), []).append(h)
        by_name.setdefault(("family", str(h.get("family"))), []).append(h)
    keys = [_key(row) for row in rows]
    smallest: dict[tuple, float] = {}
    for key, row in zip(keys, rows, strict=True):
        smallest[key] = min(smallest.get(key, np.inf), float(row.get("radius") or 1.0))
    out: list[dict | None] = []
    for key, row in zip(keys, rows, strict=True):
        mine = by_name.get(key, [])
        scale = min((float(h.get("size") or 1.0) for h in mine), default=1.0) / smallest[key]
        centre = np.asarray(row.get("center") or [], dtype=float)
        size = float(row.get("radius") or 1.0)
        best, gap = None, np.inf
        for h in mine:
            c = np.asarray(h.get("center") or [], dtype=float)
            if c.shape != centre.shape or not c.size:
                continue
            d = max(
                float(np.linalg.norm(c - centre)),
                abs(float(h.get("size") or 1.0) - scale * size) / scale,
            )
            if d < gap:
                best, gap = h, d
        if best is None or gap > _SAME_CENTRE_REL * max(size, float(best.get("size") or 0)):
            out.append(None)
            continue
        verdicts: dict = {"gravity": {}, "pushes": {}, "margins": {"gravity": {}, "pushes": {}}}
        for load in best.get("loads") or []:
            kind, _, direction = str(load["load"]).partition(" ")
            key = dict(_KINDS).get(kind)
            if key is not None:
                verdicts[key][direction] = bool(load["held"])
                verdicts["margins"][key][direction] = load.get("margin")
        verdicts["epsilon"] = best.get("epsilon")
        out.append(verdicts)
    return out


def _key(row: dict) -> tuple:
    """A row's family in the analysis's records: a hand's object by its family (its target
    is the grasp's type), a planar one by its target."""
    if "family" in row:
        return ("family", str(row["family"]))
    return ("grasp", str(row.get("target")))


def analysis_agreement(rows: list[dict], analysis: list[dict | None]) -> list[dict]:
    """Per target (a hand's: per family): how many of its gravity and push verdicts the
    analysis and MuJoCo share (of those both give), and the differing ones (object, test,
    what each says)."""
    table: dict[str, dict] = {}
    for row, mine in zip(rows, analysis, strict=True):
        name = str(row.get("family") or row.get("target"))  # a hand's by its family
        t = table.setdefault(
            name,
            {
                "target": name,
                "objects": 0,
                "gravity": [0, 0],
                "pushes": [0, 0],
                "differences": [],
            },
        )
        if mine is None:
            continue
        t["objects"] += 1
        for key in ("gravity", "pushes"):
            for direction, test in (row.get(key) or {}).items():
                said = mine[key].get(direction)
                if said is None:
                    continue
                held = bool(test["held"])
                t[key][1] += 1
                t[key][0] += int(said == held)
                if said != held:
                    margin = (mine.get("margins") or {}).get(key, {}).get(direction)
                    t["differences"].append(
                        {
                            "object": row.get("object"),
                            "test": f"{'gravity' if key == 'gravity' else 'push'} {direction}",
                            "analysis": "held" if said else "not held",
                            "mujoco": "held" if held else "not held",
                            "why": why_they_differ(test, held, margin, row.get("radius")),
                        }
                    )
    return [
        {
            **t,
            "gravity": {"agree": t["gravity"][0], "of": t["gravity"][1]},
            "pushes": {"agree": t["pushes"][0], "of": t["pushes"][1]},
        }
        for t in table.values()
    ]


def why_they_differ(test: dict, held: bool, margin, size) -> str:
    """What a differing verdict's numbers say: where MuJoCo lets go, how far the object
    moved against the test's limit (half its size: out of the hand beyond twice its size)
    or that a finger let go of it; the analysis's margin either way (the largest factor
    its load could grow by and still be balanced)."""
    said = "" if margin is None else f"the analysis balances {float(margin):.3g} x the load"
    if held:
        return f"held in MuJoCo where {said}" if said else "held in MuJoCo"
    moved, size = test.get("offset"), float(size or 0.0)
    if moved is None or not size:
        how = "let go in MuJoCo"
    elif moved >= 2.0 * size:
        how = f"pushed out of the hand in MuJoCo (moved {moved:.3g}, its size {size:.3g})"
    elif moved >= 0.5 * size:
        how = f"moved {moved:.3g} in MuJoCo (the limit: half of {size:.3g}) and stayed"
    else:
        how = f"a finger let go in MuJoCo (the object moved {moved:.3g} only)"
    return f"{how}; {said}" if said else how
