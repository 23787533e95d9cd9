"""Mirror a hand through its root frame's x = 0 plane (a right hand becomes a left hand).

With ``M = diag(-1, 1, 1)``, a point ``p`` goes to ``M p`` and a frame's rotation ``R`` to
``M R M``, which keeps it right-handed (its x axis is flipped back). A hinge axis ``a`` (a
pseudo-vector) goes to ``-M a`` in the mirrored local frame, so a positive joint angle still
flexes the finger. Inertia tensors go to ``M I M``, meshes to ``M v`` with reversed faces.

The grasp site's +x axis has a meaning (the axis pointed down in an approach, towards the little
finger); after ``M R M`` it would point to the thumb, so the mirrored grasp site is turned 180 deg
about its z axis to keep that meaning. Camera mounts keep their look (-z) and up (+y) axes as
they are under ``M R M``.
"""

from __future__ import annotations

import dataclasses
from typing import Literal

import numpy as np

from prosthesis_grasp.hands.spec import GeomSpec, HandSpec, Inertial, LinkSpec, Mount, SiteSpec
from prosthesis_grasp.transforms import Pose, matrix_to_quat

__all__ = ["mirror_hand", "mirror_pose"]

_M = np.diag([-1.0, 1.0, 1.0])


def mirror_pose(pose: Pose) -> Pose:
    """The mirror image of a frame: position ``M p``, rotation ``M R M``."""
    return Pose(_M @ pose.pos, matrix_to_quat(_M @ pose.rotation @ _M))


def _mirror_inertial(inertial: Inertial) -> Inertial:
    ixx, iyy, izz, ixy, ixz, iyz = inertial.inertia
    # M I M flips the signs of the products that involve x once.
    cx, cy, cz = (float(c) for c in _M @ np.asarray(inertial.com))
    return Inertial(inertial.mass, (cx, cy, cz), (ixx, iyy, izz, -ixy, -ixz, iyz))


def _mirror_geom(geom: GeomSpec) -> GeomSpec:
    return dataclasses.replace(geom, pose=mirror_pose(geom.pose))


def _mirror_link(link: LinkSpec) -> LinkSpec:
    joint = link.joint
    if joint is not None:
        # ``+ 0.0`` turns -0.0 into 0.0, so mirrored models print the same as written ones.
        ax, ay, az = (float(a) + 0.0 for a in -(_M @ np.asarray(joint.axis)))
        joint = dataclasses.replace(joint, axis=(ax, ay, az))
    return LinkSpec(
        link.name,
        link.parent,
        mirror_pose(link.pose),
        joint,
        _mirror_inertial(link.inertial),
        tuple(_mirror_geom(g) for g in link.geoms),
    )


def mirror_hand(spec: HandSpec, *, name: str) -> HandSpec:
    """Return the mirror image of ``spec`` (a right hand gives the left one).

    Args:
        spec: the hand to mirror.
        name: the mirrored hand's model name.
    """
    side: Literal["right", "left"] = "left" if spec.side == "right" else "right"
    turn_z = Pose(quat=(0.0, 0.0, 0.0, 1.0))
    grasp = spec.grasp_site
    return dataclasses.replace(
        spec,
        name=name,
        side=side,
        links=tuple(_mirror_link(link) for link in spec.links),
        tip_sites=tuple(SiteSpec(s.name, s.link, mirror_pose(s.pose)) for s in spec.tip_sites),
        grasp_site=SiteSpec(grasp.name, grasp.link, mirror_pose(grasp.pose) @ turn_z),
        mounts={k: Mount(m.link, mirror_pose(m.pose)) for k, m in spec.mounts.items()},
        meshes={k: (v @ _M, f[:, ::-1].copy()) for k, (v, f) in spec.meshes.items()},
    )
