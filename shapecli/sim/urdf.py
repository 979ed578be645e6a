"""A planar gripper or the MLab Hand as a URDF robot (`shapecli export --urdf`), in
the MJCF export's frames: the root link ``base`` is the MJCF's world, the palm link is
fixed on it as the MJCF's body ``palm`` (a planar design's W turned +90 deg about x, so
that its +y, from the palm towards the fingers' reach, is up), the palm the assembly's.
Each finger is a link on its joint (limits: the travel, ended where the finger meets the
palm or another finger; the other fingers mimic finger 0: URDF has no springs, so the
hand's compliant coupling is not in it), its solid as a binary STL in metres for the
visual, its convex pieces as the collision (a simulator hulls each mesh: the pieces keep
the working surface's concavity), and its mass and inertia from the solid at the
settings' density, as in the MJCF."""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

import numpy as np

from shapecli.design.file import DesignFile, as_design_file
from shapecli.design.records import HandRecord
from shapecli.geometry.se3 import rz
from shapecli.sim.drive import solid_inertial
from shapecli.sim.hand import finger_pieces, hand_finger, hand_objects, hand_torque
from shapecli.sim.planar import PlanarGripper, finger_origin, planar_objects, stall_torque
from shapecli.sim.world import SimSettings, metres_per_unit

__all__ = ["gripper_urdf", "hand_urdf"]

JOINT_SPEED = 2.0  # rad/s (m/s for a slide): the limit the URDF states, a servo's


def _stl(vertices: np.ndarray, faces: np.ndarray) -> bytes:
    import trimesh

    return trimesh.Trimesh(vertices, faces, process=False).export(file_type="stl")


def _prism(polygon: np.ndarray, thickness: float) -> tuple[np.ndarray, np.ndarray]:
    """A convex polygon (m, 2) extruded from z = 0 to ``thickness``: vertices and faces."""
    import trimesh

    points = np.concatenate([np.c_[polygon, np.zeros(len(polygon))]] * 2)
    points[len(polygon) :, 2] = thickness
    hull = trimesh.convex.convex_hull(points)
    return np.asarray(hull.vertices), np.asarray(hull.faces)


def gripper_urdf(
    design: DesignFile | dict, part_model, settings: SimSettings | None = None
) -> dict:
    """{file name: bytes}: ``NAME.urdf`` and its meshes (``NAME-meshes/``), in metres."""
    settings = settings or SimSettings()
    design = as_design_file(design)
    gripper = PlanarGripper.of(design, part_model, robot=True)
    name = design.name
    s, th = gripper.metres, gripper.thickness * gripper.metres
    mech = gripper.mechanism
    lo, hi = gripper.limits
    disks = planar_objects(design)
    effort = stall_torque(gripper, disks[0] if disks else None, settings)
    files: dict = {}
    links, joints = [_BASE, _palm_link(gripper, s)], [_mount(PLANAR_UP_RPY)]
    for k, sign in enumerate([1.0] if gripper.mirror_x is None else [1.0, -1.0]):
        link = f"finger{k}"
        origin = finger_origin(gripper, sign)
        verts, faces = gripper.finger_solid(sign, origin)
        visual = f"{name}-meshes/{link}.stl"
        files[visual] = _stl(verts, faces)
        inertial = solid_inertial(verts, faces, settings.density)
        collisions = []
        for j, piece in enumerate(gripper.pieces):
            xy = np.asarray(piece, dtype=float)
            if sign < 0:
                xy = np.stack([2 * gripper.mirror_x - xy[:, 0], xy[:, 1]], -1)
            path = f"{name}-meshes/{link}-collision-{j:03d}.stl"
            files[path] = _stl(*_prism((xy - origin) * s, th))
            collisions.append(path)
        links.append(_finger_link(link, visual, collisions, *inertial))
        joints.append(_joint(link, mech, origin * s, sign, lo, hi, s, effort, k > 0))
    return {f"{name}.urdf": _robot(name, links, joints), **files}


# the root link is MuJoCo's world of the MJCF export; the palm is mounted on it as the
# MJCF's body "palm" is: a planar design's W turned +90 deg about x (W's +y up)
_BASE = '  <link name="base"/>'
PLANAR_UP_RPY = (math.pi / 2, 0.0, 0.0)


def _mount(rpy) -> str:
    return (
        '  <joint name="palm.mount" type="fixed">\n    <parent link="base"/>\n'
        '    <child link="palm"/>\n'
        f'    <origin xyz="0 0 0" rpy="{rpy[0]:.17g} {rpy[1]:.17g} {rpy[2]:.17g}"/>\n'
        "  </joint>"
    )


def _palm_link(gripper: PlanarGripper, s: float) -> str:
    """The palm: the assembly's box (as thick as the plate), as the MJCF has it."""
    if gripper.palm is None:
        return '  <link name="palm"/>'
    (cx, cy), (hw, hh) = gripper.palm
    th = gripper.thickness * s
    z0, z1 = gripper.palm_z
    box = f'<box size="{2 * hw * s:.9g} {2 * hh * s:.9g} {(z1 - z0) * th:.9g}"/>'
    origin = f'<origin xyz="{cx * s:.9g} {cy * s:.9g} {0.5 * (z0 + z1) * th:.9g}"/>'
    geometry = f"{origin}<geometry>{box}</geometry>"
    return (
        f'  <link name="palm">\n    <visual>{geometry}</visual>\n'
        f"    <collision>{geometry}</collision>\n  </link>"
    )


def _finger_link(name, visual, collisions, mass, centre, inertia) -> str:
    i = inertia
    lines = [
        f"  <link name={quoteattr(name)}>",
        "    <inertial>",
        f'      <origin xyz="{centre[0]:.9g} {centre[1]:.9g} {centre[2]:.9g}"/>',
        f'      <mass value="{mass:.9g}"/>',
        f'      <inertia ixx="{i[0, 0]:.9g}" ixy="{i[0, 1]:.9g}" ixz="{i[0, 2]:.9g}" '
        f'iyy="{i[1, 1]:.9g}" iyz="{i[1, 2]:.9g}" izz="{i[2, 2]:.9g}"/>',
        "    </inertial>",
        f"    <visual><geometry><mesh filename={quoteattr(visual)}/></geometry></visual>",
    ]
    lines += [
        f"    <collision><geometry><mesh filename={quoteattr(p)}/></geometry></collision>"
        for p in collisions
    ]
    lines.append("  </link>")
    return "\n".join(lines)


def _joint(link, mech, origin, sign, lo, hi, s, effort, mimic) -> str:
    if mech.kind == "revolute":
        kind, axis, limits = "revolute", (0.0, 0.0, sign), (lo, hi)
    else:
        d = np.asarray(mech.direction, dtype=float)
        kind, axis, limits = "prismatic", (d[0] * sign, d[1], 0.0), (lo * s, hi * s)
    return _joint_xml(link, kind, (origin[0], origin[1], 0.0), axis, limits, effort, mimic)


def _joint_xml(link, kind, origin, axis, limits, effort, mimic) -> str:
    """A joint from the palm to ``link`` (origin in metres, limits in rad or m)."""
    assert math.isfinite(limits[0]) and math.isfinite(limits[1])
    lines = [
        f'  <joint name="{link}.joint" type="{kind}">',
        '    <parent link="palm"/>',
        f"    <child link={quoteattr(link)}/>",
        f'    <origin xyz="{origin[0]:.9g} {origin[1]:.9g} {origin[2]:.9g}"/>',
        f'    <axis xyz="{axis[0]:.9g} {axis[1]:.9g} {axis[2]:.9g}"/>',
        f'    <limit lower="{limits[0]:.9g}" upper="{limits[1]:.9g}" '
        f'effort="{abs(effort):.9g}" velocity="{JOINT_SPEED:g}"/>',
    ]
    if mimic:
        lines.append('    <mimic joint="finger0.joint" multiplier="1" offset="0"/>')
    lines.append("  </joint>")
    return "\n".join(lines)


def hand_urdf(design: DesignFile | dict, settings: SimSettings | None = None) -> dict:
    """{file name: bytes}: a hand design's ``NAME.urdf`` and meshes (``NAME-meshes/``), in
    metres: the palm disk, the fingers at 0, 120 and 240 deg on their joints (fingers 1
    and 2 mimic finger 0), each finger's solid as its visual and inertia, the convex
    pieces ``simulate`` collides with as its collision."""
    import trimesh

    settings = settings or SimSettings()
    design = as_design_file(design)
    name, hand, mech = design.name, design.hand, design.mechanism
    s = metres_per_unit(design.units)
    finger = hand_finger(design)
    pieces = finger_pieces(design)
    point, axis = mech.point, mech.axis
    axis = axis / np.linalg.norm(axis)
    lo, hi = np.radians(mech.travel_deg)
    objects = hand_objects(design, pieces=False)  # the motor's torque: places only
    effort = hand_torque(design, objects[0] if objects else None, settings)
    files: dict = {}
    links, joints = [_BASE, _hand_palm_link(hand, s)], [_mount((0.0, 0.0, 0.0))]
    for k in range(hand.fingers):
        link = f"finger{k}"
        R = rz(2 * math.pi * k / 3)
        origin = R @ point
        verts = (finger.vertices @ R.T - origin) * s
        visual = f"{name}-meshes/{link}.stl"
        files[visual] = _stl(verts, finger.faces)
        inertial = solid_inertial(verts, finger.faces, settings.density)
        collisions = []
        for j, piece in enumerate(pieces):
            hull = trimesh.convex.convex_hull((piece @ R.T - origin) * s)
            path = f"{name}-meshes/{link}-collision-{j:03d}.stl"
            files[path] = _stl(np.asarray(hull.vertices), np.asarray(hull.faces))
            collisions.append(path)
        links.append(_finger_link(link, visual, collisions, *inertial))
        joints.append(_joint_xml(link, "revolute", origin * s, R @ axis, (lo, hi), effort, k > 0))
    return {f"{name}.urdf": _robot(name, links, joints), **files}


def _hand_palm_link(hand: HandRecord, s: float) -> str:
    r, th = hand.palm_radius * s, hand.part.palm_thickness * s
    origin = f'<origin xyz="0 0 {-0.5 * th:.9g}"/>'
    geometry = f'{origin}<geometry><cylinder radius="{r:.9g}" length="{th:.9g}"/></geometry>'
    return (
        f'  <link name="palm">\n    <visual>{geometry}</visual>\n'
        f"    <collision>{geometry}</collision>\n  </link>"
    )


def _robot(name: str, links: list[str], joints: list[str]) -> bytes:
    lines = ['<?xml version="1.0"?>', f"<robot name={quoteattr(name)}>", *links, *joints]
    return "\n".join([*lines, "</robot>", ""]).encode()
