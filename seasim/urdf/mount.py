"""Mount specification: where each SEA is pinned across its joint, and with which parameters.

A :class:`SEAMount` names a hinge of the URDF, the housing pin A on the proximal (parent)
link and the rod pin B on the distal (child) link, each in that link's frame, and the
:class:`~seasim.params.SEAParams` of the actuator. The housing pin turns about the joint
axis, so A and B must lie in one plane normal to that axis ((B - A) . n = 0 at q = 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import check
from ..params import PAPER_SEA, SEAParams
from .kinematics import Kinematics
from .moment_arm import MomentArm

__all__ = [
    "SEAMount",
    "mount_vectors",
    "moment_arms",
    "auto_mounts",
    "default_geometry",
    "link_extent",
    "check_on_links",
]


@dataclass(frozen=True)
class SEAMount:
    """One SEA across one hinge."""

    joint: str
    """Name of the URDF joint (revolute or continuous) the SEA drives; also the SEA's name."""
    proximal: tuple
    """Housing pin A in the parent link frame, m."""
    distal: tuple
    """Rod pin B in the child link frame, m."""
    params: SEAParams = field(default=PAPER_SEA)
    """The SEA (the bench's chain and numbers)."""

    @property
    def name(self) -> str:
        """SEA name (= joint name); its elements are prefixed ``<name>_``."""
        return self.joint

    @property
    def prefix(self) -> str:
        return self.joint + "_"

    def validate(self, kin: Kinematics) -> "SEAMount":
        """Check the mount against ``kin``: joint exists, is a hinge, pins coplanar, L > 0, r != 0."""
        self.params.validate()
        check(self.joint in kin.joints, "mount joint", self.joint, "a joint of the URDF: " + ", ".join(kin.joints))
        j = kin.joints[self.joint]
        check(
            j.type in ("revolute", "continuous"),
            f"mount {self.joint!r} joint type",
            j.type,
            "revolute or continuous (the SEA turns a hinge)",
        )
        for label, p in (("proximal", self.proximal), ("distal", self.distal)):
            check(
                len(p) == 3 and all(isinstance(x, (int, float)) and math.isfinite(x) for x in p),
                f"mount {self.joint!r} {label}",
                p,
                "three finite coordinates in metres",
            )
        a, b, n = mount_vectors(kin, self)
        check(
            abs(float(np.dot(b - a, n))) < 1e-6,
            f"mount {self.joint!r} pins",
            (self.proximal, self.distal),
            "pins A and B in one plane normal to the joint axis ((B - A) . axis = 0)",
        )
        arm = MomentArm.from_vectors(a[None], b[None], n[None])
        lo, hi = (j.lower, j.upper) if j.lower is not None else (-math.pi, math.pi)
        q = np.linspace(lo, hi, 41)
        L = arm.length(q[:, None]).ravel()
        r = arm.r(q[:, None]).ravel()
        rng = (
            f"over the joint range [{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg"
            + (" (a continuous joint without a limit)" if j.lower is None else "")
            + f"; narrow it with --range {self.joint}=LO:HI (deg) or move the pins with --mount"
        )
        check(L.min() > 0.05, f"mount {self.joint!r} length", float(L.min()), "an actuator at least 0.05 m long " + rng)
        check(
            np.all(np.abs(r) > 0.005) and (np.all(r > 0) or np.all(r < 0)),
            f"mount {self.joint!r} moment arm",
            (float(r.min()), float(r.max())),
            "a moment arm of one sign, |r| > 5 mm, " + rng,
        )
        qc = 0.5 * (lo + hi)
        dl = L - arm.length(np.array([qc]))[0]
        check(
            np.abs(dl).max() < self.params.nut_travel,
            f"mount {self.joint!r} stroke",
            float(np.abs(dl).max()),
            f"an actuator stroke within the nut travel +-{self.params.nut_travel} m " + rng,
        )
        return self


def mount_vectors(kin: Kinematics, mount: SEAMount):
    """(a, b, n): A - O, B(q = 0) - O and the unit axis, in the parent link frame (see :mod:`.moment_arm`)."""
    j = kin.joints[mount.joint]
    a = np.asarray(mount.proximal, float) - j.pos
    b = j.rot @ np.asarray(mount.distal, float)
    return a, b, j.axis_parent


def moment_arms(kin: Kinematics, mounts) -> MomentArm:
    """The :class:`MomentArm` of all ``mounts`` (in their order)."""
    vecs = [mount_vectors(kin, m) for m in mounts]
    return MomentArm.from_vectors(*(np.array([v[i] for v in vecs]) for i in range(3)))


def link_extent(kin: Kinematics, link: str) -> tuple:
    """(lo, hi) corners (m, link frame) of what makes up ``link``: its origin, child joints, COM, geoms."""
    L = kin.links[link]
    pts = [np.zeros(3), np.asarray(L.com, float)] + [np.asarray(j.pos, float) for j in kin.children(link)]
    for g in L.geoms:
        c = np.asarray(g.pos, float)
        half = (
            np.asarray(g.size, float) / 2
            if g.kind == "box"
            else np.full(3, max(g.size[0], g.size[1] / 2))
            if g.kind == "cylinder"
            else np.full(3, g.size[0])
            if g.kind == "sphere"
            else np.zeros(3)
        )
        pts += [c - half, c + half]
    pts = np.array(pts)
    return pts.min(axis=0), pts.max(axis=0)


def check_on_links(kin: Kinematics, mount: SEAMount, world_holds_root: bool = True) -> None:
    """Both pins within their link's extent (:func:`link_extent`) plus a margin of 3 cm or 25 %.

    A link without geoms has no shape to check against and is skipped, and so is the root
    link when the world (or the body-weight-support frame) holds it: the housing is then
    pinned to that frame.
    """
    j = kin.joints[mount.joint]
    for label, link, p in (("proximal", j.parent, mount.proximal), ("distal", j.child, mount.distal)):
        if not kin.links[link].geoms or (link == kin.root and world_holds_root):
            continue
        lo, hi = link_extent(kin, link)
        margin = max(0.03, 0.25 * float(np.linalg.norm(hi - lo)))
        ok = np.all(np.asarray(p) >= lo - margin) and np.all(np.asarray(p) <= hi + margin)
        check(
            bool(ok),
            f"mount {mount.joint!r} {label} pin",
            tuple(round(float(x), 4) for x in p),
            f"a point on link {link!r} (within its extent {np.round(lo, 3).tolist()} .. {np.round(hi, 3).tolist()} m "
            f"+ {margin:.3f} m); set the geometry with --mount {mount.joint}=rho,housing,lateral (m)",
        )


def default_geometry(kin: Kinematics, joint: str) -> tuple:
    """(rho, housing, lateral), m, scaled to the robot: the shipped exo's 6 cm / 25 cm where links are long.

    The housing pin sits at 80 % of the proximal link length (the joint's distance from the
    parent link's origin) up to 0.25 m, and not below 8 cm (an SEA shorter than that cannot hold
    the bench's chain); the rod pin at 24 % of that (the shipped ratio 0.06 / 0.25).
    """
    j = kin.joints[joint]
    length = float(np.linalg.norm(j.pos))
    if length < 1e-3:
        lo, hi = link_extent(kin, j.parent)
        length = float(np.linalg.norm(hi - lo))
    housing = float(np.clip(0.8 * length, 0.08, 0.25)) if length > 0 else 0.25
    return 0.24 * housing, housing, 0.0


def auto_mounts(
    kin: Kinematics,
    joints,
    params: SEAParams | dict = PAPER_SEA,
    geometry: dict | None = None,
    rho: float | None = None,
    reach: float | None = None,
) -> tuple:
    """Mounts for a URDF seasim did not write, by the same design rule as the shipped exo.

    A is ``housing`` from the joint, perpendicular to the axis (towards the parent link's origin
    when that direction is usable); B is ``rho`` from the joint, perpendicular to both the axis
    and A's direction at mid-range; both are shifted ``lateral`` along the axis.

    Parameters
    ----------
    params : SEAParams or dict
        The SEA of every joint, or joint name -> SEAParams (missing joints: the paper's SEA).
    geometry : dict, optional
        Joint name -> (rho, housing, lateral), m; default :func:`default_geometry`.
    rho, reach : float, optional
        One rod-pin distance and housing distance for every joint (m), overriding the default.
    """
    out = []
    geometry = dict(geometry or {})
    for name in geometry:
        check(name in joints, "--mount joint", name, "one of the --sea joints: " + ", ".join(joints))
    for name in joints:
        check(name in kin.joints, "--sea joint", name, "a joint of the URDF: " + ", ".join(kin.joints))
        j = kin.joints[name]
        check(
            j.type in ("revolute", "continuous"),
            f"--sea joint {name!r} type",
            j.type,
            "revolute or continuous (the SEA turns a hinge)",
        )
        g_rho, g_housing, lateral = geometry.get(name) or default_geometry(kin, name)
        if name not in geometry:
            g_rho = rho if rho is not None else g_rho
            g_housing = reach if reach is not None else g_housing
        n = j.axis_parent
        u = -j.pos.copy()  # towards the parent link origin
        u -= np.dot(u, n) * n
        if np.linalg.norm(u) < 1e-6:
            trial = np.eye(3)[int(np.argmin(np.abs(n)))]
            u = trial - np.dot(trial, n) * n
        u /= np.linalg.norm(u)
        lo, hi = (j.lower, j.upper) if j.lower is not None else (-1.0, 1.0)
        qc = 0.5 * (lo + hi)
        c, s = math.cos(-qc), math.sin(-qc)  # rotate w back by -qc about n (Rodrigues)
        com = np.asarray(kin.links[j.child].com, float)
        best = None
        for w in (np.cross(n, u), -np.cross(n, u)):  # perpendicular to the line at mid-range, on either side:
            b = g_rho * (w * c + np.cross(n, w) * s + n * np.dot(n, w) * (1 - c)) + lateral * n
            B = j.rot.T @ b  # the side nearer the child link's COM (pin on the link)
            if best is None or np.linalg.norm(B - com) < np.linalg.norm(best - com) - 1e-12:
                best = B
        B = best
        A = j.pos + g_housing * u + lateral * n
        p = params.get(name, PAPER_SEA) if isinstance(params, dict) else params
        out.append(SEAMount(name, tuple(float(x) for x in A), tuple(float(x) for x in B), p))
    return tuple(out)
