"""A catalogue of serial chains: Horn's 3-DOF chain, the MIT–Scheinman arm, the PUMA 560.

Horn, Hirokawa and Vazirani (MIT AI Memo 478, 1977) print no numbers; the default
dimensions here are illustrative (SI) and every one is a parameter.
"""

from __future__ import annotations

import math

import numpy as np

from .model import SerialChain, box, dh_chain, link, point_mass, rigid_body, solid_cylinder, thin_rod

__all__ = ["horn_chain", "scheinman_arm", "puma560", "CATALOGUE"]

G = 9.81


def _local(B, p):
    """A point given in the joint's motion frame, expressed in the link frame B⁻¹ p."""
    B = np.asarray(B)
    return B[:3, :3].T @ (np.asarray(p, float) - B[:3, 3])


def horn_chain(
    *,
    column_mass=10.0,
    column_radius=0.1,
    column_height=0.5,
    m2=4.0,
    a2=0.5,
    m3=3.0,
    a3=0.4,
    M2=1.0,
    payload=2.0,
    gravity=(0.0, 0.0, -G),
) -> SerialChain:
    """Horn's three-link chain (MIT AI Memo 478): a column turning about the vertical, shoulder, elbow.

    The column is a solid cylinder (mass ``column_mass`` kg, radius, height m) about the vertical
    axis; links 2 and 3 are thin rods (``m2``, ``m3`` kg; ``a2``, ``a3`` m) with point masses
    ``M2`` at the end of link 2 and ``payload`` (Horn's M₃) at the end of link 3.  θ2 is measured
    from the vertical and θ3 from link 2, as in the memo (θ = 0: the arm points straight up);
    the shoulder is at the top of the column, at height ``column_height``.
    """
    rows = [[0.0, -math.pi / 2, column_height, 0.0], [a2, 0.0, 0.0, -math.pi / 2], [a3, 0.0, 0.0, 0.0]]
    # link 1 frame: Rz(q1) Tz(H) Rx(-90deg): the column's centre is H/2 below, its axis is frame-1 -y
    links = [
        link(
            "column",
            [
                solid_cylinder(
                    column_mass,
                    column_radius,
                    column_height,
                    centre=(0.0, column_height / 2, 0.0),
                    axis=(0.0, 1.0, 0.0),
                )
            ],
        ),
        link("upper arm", [thin_rod(m2, (-a2, 0.0, 0.0), (0.0, 0.0, 0.0)), point_mass(M2, (0.0, 0.0, 0.0))]),
        link(
            "forearm",
            [thin_rod(m3, (-a3, 0.0, 0.0), (0.0, 0.0, 0.0))]
            + ([point_mass(payload, (0.0, 0.0, 0.0))] if payload else []),
        ),
    ]
    return dh_chain(
        rows,
        links,
        names=["waist", "shoulder", "elbow"],
        gravity=gravity,
        name="Horn's three-link chain" + (f" with a {payload:g} kg payload" if payload else ""),
        description="Horn, Hirokawa & Vazirani, MIT AI Memo 478 (1977): column as a solid cylinder, "
        "links 2 and 3 as thin rods, point masses at the ends of links 2 and 3",
    )


def scheinman_arm(
    *,
    column_mass=8.0,
    column_radius=0.08,
    column_height=0.4,
    shoulder_offset=0.1,
    m2=3.0,
    a2=0.35,
    elbow_offset=-0.05,
    m3=2.0,
    a3=0.3,
    M2=0.8,
    payload=1.0,
    gravity=(0.0, 0.0, -G),
) -> SerialChain:
    """The MIT–Scheinman electric arm's first three joints, with offsets (Memo 478, fig. 9).

    As :func:`horn_chain`, but link 2 sits ``shoulder_offset`` m along the shoulder axis from the
    column and link 3 ``elbow_offset`` m along the elbow axis from link 2.  Dimensions are
    illustrative.
    """
    rows = [
        [0.0, -math.pi / 2, column_height, 0.0],
        [a2, 0.0, shoulder_offset, -math.pi / 2],
        [a3, 0.0, elbow_offset, 0.0],
    ]
    links = [
        link(
            "column",
            [
                solid_cylinder(
                    column_mass,
                    column_radius,
                    column_height,
                    centre=(0.0, column_height / 2, 0.0),
                    axis=(0.0, 1.0, 0.0),
                )
            ],
        ),
        link(
            "upper arm",
            [
                thin_rod(m2, (-a2, 0.0, 0.0), (0.0, 0.0, 0.0)),
                point_mass(M2, (0.0, 0.0, 0.0)),
                box(0.3, (0.05, 0.05, abs(shoulder_offset) + 0.05), centre=(-a2, 0.0, -shoulder_offset / 2)),
            ],
        ),
        link(
            "forearm",
            [thin_rod(m3, (-a3, 0.0, 0.0), (0.0, 0.0, 0.0))]
            + ([point_mass(payload, (0.0, 0.0, 0.0))] if payload else []),
        ),
    ]
    return dh_chain(
        rows,
        links,
        names=["waist", "shoulder", "elbow"],
        gravity=gravity,
        name="MIT-Scheinman arm (3 DOF, with offsets)",
        description="Horn, Hirokawa & Vazirani, MIT AI Memo 478: the device with offsets",
    )


#: Corke's PUMA 560 (Robotics Toolbox ``models.DH.Puma560``; Armstrong, Khatib & Burdick 1986 masses,
#: Corke & Armstrong-Helouvry 1994 inertias): (a, alpha, d, theta) and m, r, (Ixx, Iyy, Izz).
PUMA560_DH = np.array(
    [
        [0.0, math.pi / 2, 0.6718299999999999, 0.0],
        [0.4318, 0.0, 0.0, 0.0],
        [0.0203, -math.pi / 2, 0.15005, 0.0],
        [0.0, math.pi / 2, 0.4318, 0.0],
        [0.0, -math.pi / 2, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0],
    ]
)
PUMA560_MASS = [0.0, 17.4, 4.8, 0.82, 0.34, 0.09]
PUMA560_COM = [(0, 0, 0), (-0.3638, 0.006, 0.2275), (-0.0203, -0.0141, 0.070), (0, 0.019, 0), (0, 0, 0), (0, 0, 0.032)]
PUMA560_INERTIA = [
    (0, 0.35, 0),
    (0.13, 0.524, 0.539),
    (0.066, 0.086, 0.0125),
    (1.8e-3, 1.3e-3, 1.8e-3),
    (0.3e-3, 0.4e-3, 0.3e-3),
    (0.15e-3, 0.15e-3, 0.04e-3),
]


def puma560(*, payload=0.0, gravity=(0.0, 0.0, -G)) -> SerialChain:
    """The PUMA 560 with Corke's standard DH table and rigid-body parameters (no motor inertia or friction).

    ``payload`` kg is a point mass at the origin of frame 6.
    """
    links = [
        link(f"link{i + 1}", [rigid_body(m, c, np.diag(I))])
        for i, (m, c, I) in enumerate(zip(PUMA560_MASS, PUMA560_COM, PUMA560_INERTIA))
    ]
    if payload:
        links[-1] = link("link6", links[-1].parts + (point_mass(payload, (0, 0, 0)),))
    return dh_chain(
        PUMA560_DH,
        links,
        gravity=gravity,
        name="PUMA 560",
        description="Unimation PUMA 560, standard DH, Corke's parameters (Robotics Toolbox)",
    )


CATALOGUE = {"horn": horn_chain, "scheinman": scheinman_arm, "puma560": puma560}
