"""The holding analysis against MuJoCo (sim/agreement.py): objects matched by grasp and
centre, verdicts compared load by load, unmatched objects left out."""

from shapecli.sim.agreement import analysis_agreement, matched_analysis


def _hold(grasp, centre, size, gravity, pushes):
    loads = [{"load": f"gravity {d}", "held": h} for d, h in gravity.items()]
    loads += [{"load": f"push {d}", "held": h} for d, h in pushes.items()]
    return {"grasp": grasp, "center": centre, "size": size, "loads": loads, "epsilon": 0.3}


def _row(target, centre, radius, gravity, pushes, name="o"):
    return {
        "target": target,
        "object": name,
        "center": centre,
        "radius": radius,
        "gravity": {d: {"held": h} for d, h in gravity.items()},
        "pushes": {d: {"held": h} for d, h in pushes.items()},
    }


def test_verdicts_are_matched_by_grasp_and_centre_and_counted():
    holds = [
        _hold("disks", [0.0, 15.0], 15.0, {"+x": True, "+z": False}, {"+x": True}),
        _hold("disks", [0.0, 30.0], 30.0, {"+x": True, "+z": True}, {"+x": False}),
        _hold("other", [0.0, 15.0], 15.0, {"+x": False}, {}),
    ]
    rows = [
        _row("disks", [0.0, 30.0], 30.0, {"+x": True, "+z": True}, {"+x": True}, "big"),
        _row("disks", [0.0, 15.0 + 1e-9], 15.0, {"+x": True, "+z": True}, {"+x": True}, "small"),
        _row("disks", [0.0, 22.0], 22.0, {"+x": True}, {}, "unanalysed"),
    ]
    analysis = matched_analysis(rows, holds)
    assert analysis[0]["gravity"] == {"+x": True, "+z": True}
    assert analysis[0]["pushes"] == {"+x": False}
    assert analysis[1]["gravity"] == {"+x": True, "+z": False}  # not the other grasp's
    assert analysis[2] is None  # no analysed object there
    (table,) = analysis_agreement(rows, analysis)
    assert table["objects"] == 2
    assert table["gravity"] == {"agree": 3, "of": 4}
    assert table["pushes"] == {"agree": 1, "of": 2}
    assert {(d["object"], d["test"], d["analysis"], d["mujoco"]) for d in table["differences"]} == {
        ("small", "gravity +z", "not held", "held"),
        ("big", "push +x", "not held", "held"),
    }


def test_a_hand_object_is_matched_by_its_family_not_its_grasp_type():
    """A hand's rows name the grasp's type as their target; two objects of two grasps at one
    centre (a sphere and a lying cylinder of one radius) are told apart by family."""
    holds = [
        {**_hold("balls", [0.0, 0.0, 0.75], 0.75, {"+z": True}, {}), "family": "balls"},
        {**_hold("lying", [0.0, 0.0, 0.75], 0.75, {"+z": False}, {}), "family": "lying.finger0"},
    ]
    rows = [
        {
            **_row("circular_enveloping", [0.0, 0.0, 0.75], 0.75, {"+z": True}, {}),
            "family": "balls",
        },
        {
            **_row("prismatic_enveloping", [0.0, 0.0, 0.75], 0.75, {"+z": True}, {}),
            "family": "lying.finger0",
        },
    ]
    analysis = matched_analysis(rows, holds)
    assert [a["gravity"]["+z"] for a in analysis] == [True, False]
    tables = analysis_agreement(rows, analysis)
    assert [t["target"] for t in tables] == ["balls", "lying.finger0"]
    assert [t["gravity"] for t in tables] == [{"agree": 1, "of": 1}, {"agree": 0, "of": 1}]


def test_objects_of_one_family_at_one_centre_are_told_apart_by_size():
    """A hand's fingertip spheres all sit at one centre: each row gets its own size's
    verdicts, the analysis's size a fixed multiple of the row's radius (a prism's side
    against its half side); a size the analysis has no record of is left out."""
    holds = [
        {**_hold("tips", [0.0, 0.0, 3.0], 2 * r, {"+z": r > 0.5}, {}), "family": "tips"}
        for r in (0.375, 0.5, 0.75)
    ]
    rows = [
        {**_row("circular_fingertip", [0.0, 0.0, 3.0], r, {"+z": True}, {}), "family": "tips"}
        for r in (0.75, 0.375, 0.6, 0.5)
    ]
    analysis = matched_analysis(rows, holds)
    assert [None if a is None else a["gravity"]["+z"] for a in analysis] == [
        True,
        False,
        None,
        False,
    ]


def test_a_difference_says_what_mujoco_did_and_the_analysis_margin():
    """Each differing verdict says why in numbers: pushed out (moved past twice its size),
    moved past half its size and stayed, or a finger let go (moved little); held in MuJoCo
    where the analysis balances only part of the load."""
    holds = [
        {
            **_hold("disks", [0.0, 10.0], 10.0, {"+x": True}, {"+x": True, "-x": True}),
            "loads": [
                {"load": "gravity +x", "held": True, "margin": 3.0},
                {"load": "push +x", "held": True, "margin": 1.02},
                {"load": "push -x", "held": False, "margin": 0.8},
                {"load": "push +y", "held": True, "margin": 1.5},
            ],
        }
    ]
    row = _row("disks", [0.0, 10.0], 10.0, {"+x": True}, {})
    row["pushes"] = {
        "+x": {"held": False, "offset": 25.0},
        "-x": {"held": True, "offset": 1.0},
        "+y": {"held": False, "offset": 6.0},
    }
    (table,) = analysis_agreement([row], matched_analysis([row], holds))
    why = {d["test"]: d["why"] for d in table["differences"]}
    assert why["push +x"] == (
        "pushed out of the hand in MuJoCo (moved 25, its size 10); "
        "the analysis balances 1.02 x the load"
    )
    assert why["push -x"] == "held in MuJoCo where the analysis balances 0.8 x the load"
    assert why["push +y"].startswith("moved 6 in MuJoCo (the limit: half of 10) and stayed")
    row["pushes"]["+y"]["offset"] = 0.5
    (table,) = analysis_agreement([row], matched_analysis([row], holds))
    assert [d["why"] for d in table["differences"] if d["test"] == "push +y"][0].startswith(
        "a finger let go in MuJoCo (the object moved 0.5 only)"
    )
