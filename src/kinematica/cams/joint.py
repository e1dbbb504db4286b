"""The cam joint of the planar model: a follower point on the cam's pitch curve (1 equation).

With ``C`` the cam centre (a point of the cam body ``i``), ``P`` the roller
centre / knife tip (a point of the follower body ``j``), ``d = P - C``,
``rho = |d|`` and ``psi = atan2(d) - phi_i - delta`` the polar angle of ``P``
in the cam's frame (``delta`` turns the cam file's frame onto the sketch)::

    Phi = rho - r(psi) = 0

with ``r(psi)`` the pitch curve in polar form (:class:`~kinematica.cams.profile.PitchCurve`,
exact ``r'``, ``r''``).  With ``e = d/rho``, ``n = perp(e)`` and ``g = e - r' n / rho``:

* ``dPhi/dr_j = g``, ``dPhi/dphi_j = g · perp(A_j s_j)``;
* ``dPhi/dr_i = -g``, ``dPhi/dphi_i = -g · perp(A_i s_i) + r'``;
* ``gamma = -(g · (A_i s_i w_i² - A_j s_j w_j²) + rho thd² - r'' psid² + 2 r' thd rhod / rho)``

where ``thd = n · d'/rho`` (the turning rate of ``d``), ``psid = thd - w_i`` and ``rhod = e · d'``.
"""

from __future__ import annotations

import math

import numpy as np


def _perp(v):
    return np.stack((-v[..., 1], v[..., 0]), axis=-1)


def _dot(a, b):
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]


def cam_rows(el, st, need_gamma=False):
    """Residual, Jacobian blocks, nu and gamma of a :class:`~kinematica.model.mechanism.Cam` element.

    Parameters
    ----------
    el : Cam
    st : kinematica.kinematics.constraints.BodyStates

    Returns
    -------
    phi : ndarray, shape (..., 1)
        m.
    jac_i, jac_j : ndarray, shape (..., 1, 3)
    nu, gamma : ndarray, shape (..., 1)
    """
    i, j = el.i, el.j
    batch = st.batch
    Asi = st.A(i, el.s_i)
    Asj = st.A(j, el.s_j)
    d = st.r[..., j, :] + Asj - st.r[..., i, :] - Asi
    rho = np.sqrt(_dot(d, d))
    e = d / rho[..., None]
    n = _perp(e)
    psi = np.arctan2(d[..., 1], d[..., 0]) - st.phi[..., i] - el.psi_offset
    r, r1, r2 = el.pitch.polar(psi)
    phi = (rho - r)[..., None]
    g = e - (r1 / rho)[..., None] * n
    ji = np.zeros(batch + (1, 3))
    jj = np.zeros(batch + (1, 3))
    ji[..., 0, :2] = -g
    ji[..., 0, 2] = -_dot(g, _perp(Asi)) + r1
    jj[..., 0, :2] = g
    jj[..., 0, 2] = _dot(g, _perp(Asj))
    gamma = None
    if need_gamma:
        wi, wj = st.w[..., i], st.w[..., j]
        dd = st.rd[..., j, :] + wj[..., None] * _perp(Asj) - st.rd[..., i, :] - wi[..., None] * _perp(Asi)
        thd = _dot(n, dd) / rho
        rhod = _dot(e, dd)
        psid = thd - wi
        quad = _dot(g, Asi * wi[..., None] ** 2 - Asj * wj[..., None] ** 2)
        rest = quad + rho * thd ** 2 - r2 * psid ** 2 + 2 * r1 * thd * rhod / rho
        gamma = (-rest)[..., None]
    return phi, ji, jj, np.zeros(batch + (1,)), gamma


def compile_cam_joint(js, _unused_i=None, _unused_j=None, loc=(), source=None):
    """Resolve a cam joint's profile (called by the mechanism compiler).

    Parameters
    ----------
    js : CamSpec
    loc : tuple
        Field path of the joint, for problems.
    source : str, optional
        The mechanism file (a relative cam file is found beside it).

    Returns
    -------
    fields : dict or None
        ``design`` (the CamDesign) and ``ftype`` (``"knife_edge"`` or ``"roller"``); None on problems.
    problems : list of (location, message)
    """
    from .errors import CamError
    from .files import resolve_profile

    problems = []
    try:
        design = resolve_profile(js.profile, source)
    except CamError as exc:
        where = f" ({exc.source})" if exc.source and not isinstance(js.profile, dict) else ""
        for p in exc.problems:
            problems.append(((*loc, "profile"), f"the cam{where}: " + p.format()))
        return None, problems
    f = design.follower
    if not f.is_point:
        problems.append(((*loc, "profile"), f"the cam's follower is a {f.type}; the planar cam joint takes "
                                            "knife-edge and roller followers (the contact of a point on the pitch curve)"))
        return None, problems
    ftype = "knife_edge" if f.type == "knife_edge" else "roller"
    if js.follower is not None and js.follower != ftype:
        problems.append(((*loc, "follower"), f"is {js.follower!r} but the cam file's follower is a {f.type}"))
    return dict(design=design, ftype=ftype), problems


def place_cam_joint(design, centre, point, cam_angle, loc):
    """Orient the cam file's frame on the sketch: the pitch point at *cam_angle* points at *point*.

    Returns ``(pitch, psi_offset, problems)``.
    """
    from .errors import CamError
    from .profile import PitchCurve

    try:
        pitch = PitchCurve(design.program, design.follower)
    except CamError as exc:
        return None, 0.0, [((*loc, "profile"), p.message) for p in exc.problems]
    p0 = pitch.point(np.array([cam_angle]))[0]
    dx, dy = point[0] - centre[0], point[1] - centre[1]
    dist = math.hypot(dx, dy)
    want = math.hypot(p0[0], p0[1])
    problems = []
    if abs(dist - want) > 1e-7 * max(want, 1e-12):
        problems.append(((*loc, "follower_point"), f"is {dist:.9g} m from the cam centre, but the pitch curve at "
                                                   f"cam angle {math.degrees(cam_angle):.6g}° is {want:.9g} m from it "
                                                   f"(base + roller radius + displacement)"))
    delta = math.atan2(dy, dx) - math.atan2(p0[1], p0[0])
    return pitch, delta, problems
