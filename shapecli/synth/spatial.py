"""Spatial contact families: strips and patches (docs/conventions.md §2 "Spatial families";
thesis §8).

*Strips* are 1-parameter families in 3D (a point and its tangent plane per sample, e.g.
one sphere size per sample): the configuration at which each constraint is met obeys the
same scalar ODE as in the plane, t'(l) = (n . p') / (n . v(p, t)), solved by
:func:`shapecli.synth.planar.integrate_configuration`; the strip on the effector at t = 0 is
alpha(l) = A(t(l))^-1 p(l) with normals R(t)^T n(l).

*Patches* are 2-parameter families (p(lam, mu), n(lam, mu)) on a grid, e.g. a cylinder's
line contact swept over sizes. Requiring both derivatives of alpha to lie in the
propagated tangent plane gives grad t = (n . p_lam, n . p_mu) / (n . v); a gradient field
exists only if the requested tangent planes are compatible, so t is found by least squares
on the grid and the residual is reported: it measures how compatible the patch is.

The finger surface through the strips and patches is :mod:`shapecli.synth.hand`'s, the
MLab Hand's strips :mod:`shapecli.targets.mlab_hand`'s; the 3D first contact is checked in
:mod:`shapecli.checks.first_contact3d`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.errors import InfeasibleFamily
from shapecli.geometry.polyline import angle_between
from shapecli.mechanisms.base import Mechanism
from shapecli.synth.ode import integrate_configuration, to_orbit_space
from shapecli.targets.family import ContactFamily

__all__ = ["PatchSolution", "StripSolution", "solve_patch", "solve_strip"]


@dataclass(frozen=True)
class StripSolution:
    """A strip on the effector at t = 0.

    Attributes
    ----------
    l, t : (n,) float
        Samples and the configuration at which each is met.
    points, normals : (n, 3) float
        The requested contacts (workspace).
    shape, shape_normals : (n, 3) float
        The strip at t = 0 and the effector's outward normals along it.
    normal_error_deg : (n,) float
        Angle between the strip's tangent plane condition and the propagated normal:
        90 deg minus the angle between the strip's tangent (from the ODE's dense output)
        and the normal, 0 for an exact strip.
    """

    name: str
    l: NDArray[np.float64]
    t: NDArray[np.float64]
    points: NDArray[np.float64]
    normals: NDArray[np.float64]
    shape: NDArray[np.float64]
    shape_normals: NDArray[np.float64]
    normal_error_deg: NDArray[np.float64]


def solve_strip(
    mechanism: Mechanism, family: ContactFamily, t_start: float, size: float
) -> StripSolution:
    """Integrate t(l) for a spatial 1-parameter family and map it to the effector.

    The strip's tangent d alpha/dl = R^T (p' - t' v) is evaluated exactly from the ODE's
    solution, so ``normal_error_deg`` is an independent measure of the result.
    """
    sol = integrate_configuration(mechanism, family, t_start, size)
    t = sol.y[0]
    shape, shape_normals = to_orbit_space(mechanism, family.points, family.normals, t)
    p, dp, n = family.points, family.tangent(family.l), family.normals
    v = mechanism.velocity(p, t)
    rate = np.sum(n * dp, axis=1) / np.sum(n * v, axis=1)  # t'(l) at the solution's t
    R_t = np.swapaxes(mechanism.pose(t)[:, :3, :3], 1, 2)
    tangent = np.einsum("kij,kj->ki", R_t, dp - rate[:, None] * v)
    # a strip that stops (one effector point making a run of contacts: the contact curve
    # runs along a motion orbit) has a cusp, as in the plane (ode._check_no_cusp)
    speed = np.linalg.norm(tangent, axis=1) / np.linalg.norm(dp, axis=1)
    slow = np.flatnonzero(speed < tol.CUSP_SPEED_REL)
    if slow.size:
        k = int(slow[0])
        raise InfeasibleFamily(
            family.name,
            k,
            "the contact points move along the mechanism's motion orbit there (the strip's "
            f"speed drops to {speed[k]:.2g} of theirs), so one effector point would make "
            "these contacts and the strip has a cusp",
            "let the contacts cross the motion more steeply, or move the joint",
        )
    cos = np.sum(tangent * shape_normals, axis=1) / np.linalg.norm(tangent, axis=1)
    error = np.degrees(np.abs(np.arcsin(np.clip(cos, -1.0, 1.0))))
    return StripSolution(family.name, family.l, t, p, n, shape, shape_normals, error)


@dataclass(frozen=True)
class PatchSolution:
    """A patch on the effector at t = 0.

    Attributes
    ----------
    t : (m, k) float
        Configuration of each grid constraint (least squares).
    shape, shape_normals : (m, k, 3) float
    gradient_residual : float
        RMS of grad t - (n . p_lam, n . p_mu) / (n . v) over the grid, scaled by the
        grid spacing (a change of t across one cell): 0 for a compatible patch.
    normal_error_deg : (m, k) float
        Angle between the normal of the mapped surface (alpha_lam x alpha_mu) and the
        propagated normal R(t)^T n: the incompatibility where it shows.
    """

    name: str
    t: NDArray[np.float64]
    shape: NDArray[np.float64]
    shape_normals: NDArray[np.float64]
    gradient_residual: float
    normal_error_deg: NDArray[np.float64]


def _difference_matrix(n: int, h: float):
    """Second-order finite differences on a uniform grid (as numpy.gradient, edge_order=2)."""
    from scipy.sparse import lil_matrix

    D = lil_matrix((n, n))
    for i in range(1, n - 1):
        D[i, i - 1], D[i, i + 1] = -0.5 / h, 0.5 / h
    if n >= 3:
        D[0, :3] = np.array([-3.0, 4.0, -1.0]) / (2 * h)
        D[n - 1, n - 3 :] = np.array([1.0, -4.0, 3.0]) / (2 * h)
    else:
        D[0, :2] = D[1, :2] = np.array([-1.0, 1.0]) / h
    return D.tocsr()


def solve_patch(
    name: str,
    mechanism: Mechanism,
    points: NDArray,
    normals: NDArray,
    t_anchor: float,
    lam: tuple[float, float] = (0.0, 1.0),
    mu: tuple[float, float] = (0.0, 1.0),
) -> PatchSolution:
    """Least-squares configuration field t(lam, mu) of a patch, anchored t(0, 0) = t_anchor.

    Parameters
    ----------
    points, normals : (m, k, 3) float
        The contacts on a uniform (lam, mu) grid; normals unit and effector-outward.
    lam, mu : (lo, hi)
        The grid's parameter ranges (they scale the derivatives only).

    Notes
    -----
    The right-hand side depends on t through n . v(p, t) (not for a revolute joint); the
    least-squares problem is iterated to a fixed point, ``PATCH_MAX_ITER`` times at most.

    Raises
    ------
    InfeasibleFamily
        A constraint with n . v <= 0 (wrong side or singular) at the current t, or no
        convergence.
    """
    from scipy.sparse import identity, kron, vstack
    from scipy.sparse.linalg import lsqr

    P = np.asarray(points, dtype=float)
    N = np.asarray(normals, dtype=float)
    m, k = P.shape[:2]
    h_lam = (lam[1] - lam[0]) / (m - 1)
    h_mu = (mu[1] - mu[0]) / (k - 1)
    p_lam = np.gradient(P, h_lam, axis=0, edge_order=2)
    p_mu = np.gradient(P, h_mu, axis=1, edge_order=2)
    D_lam = kron(_difference_matrix(m, h_lam), identity(k))
    D_mu = kron(identity(m), _difference_matrix(k, h_mu))
    anchor = np.zeros((1, m * k))
    anchor[0, 0] = 1.0
    A = vstack([D_lam * h_lam, D_mu * h_mu, anchor]).tocsr()
    t = np.full((m, k), float(t_anchor))
    for _ in range(tol.PATCH_MAX_ITER):
        v = mechanism.velocity(P.reshape(-1, 3), t.ravel()).reshape(P.shape)
        nv = np.sum(N * v, axis=-1)
        speed = np.linalg.norm(v, axis=-1)
        bad = np.argwhere(nv <= tol.SINGULAR_COS * speed)
        if bad.size:
            i, j = bad[0]
            raise InfeasibleFamily(
                name,
                int(i * k + j),
                f"n . v <= 0 at grid point ({i}, {j}): the effector does not move into the "
                "object there",
                "flip the patch's normals or reverse the mechanism's travel",
            )
        g_lam = np.sum(N * p_lam, axis=-1) / nv
        g_mu = np.sum(N * p_mu, axis=-1) / nv
        b = np.concatenate([g_lam.ravel() * h_lam, g_mu.ravel() * h_mu, [t_anchor]])
        new = lsqr(A, b, atol=1e-15, btol=1e-15, iter_lim=20 * m * k)[0].reshape(m, k)
        change = float(np.max(np.abs(new - t)))
        t = new
        if change <= tol.PATCH_TOL * max(1.0, float(np.max(np.abs(t)))):
            break
    else:
        raise InfeasibleFamily(name, 0, "the patch's configuration field did not converge")
    residual = A @ t.ravel() - b
    rms = float(math.sqrt(np.mean(residual[:-1] ** 2)))
    shape, shape_normals = to_orbit_space(mechanism, P.reshape(-1, 3), N.reshape(-1, 3), t.ravel())
    shape = shape.reshape(P.shape)
    shape_normals = shape_normals.reshape(P.shape)
    a_lam = np.gradient(shape, h_lam, axis=0, edge_order=2)
    a_mu = np.gradient(shape, h_mu, axis=1, edge_order=2)
    surface_normal = np.cross(a_lam, a_mu)
    surface_normal /= np.linalg.norm(surface_normal, axis=-1, keepdims=True)
    side = np.where(np.sum(surface_normal * shape_normals, axis=-1, keepdims=True) >= 0, 1.0, -1.0)
    error = np.degrees(angle_between(side * surface_normal, shape_normals))
    return PatchSolution(name, t, shape, shape_normals, rms, error)
