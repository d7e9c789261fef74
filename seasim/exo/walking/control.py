"""The walking controller: the exo's joint impedance cascade with gains scheduled by the gait phase.

:class:`WalkController` is :class:`seasim.exo.control.cascade.ExoController` (joint impedance about the
planned reference, the planned feed-forward torque, r(q), the SEA force loop) whose stiffness
and damping follow the plan: a stance leg gets the stance gains (a stiff ankle, which has to
hold the whole body over the foot), a swing leg the swing gains (a light foot on a stiff ankle
servo would ring against the SEA force loop), blended over ``blend_s`` at each phase change.
The gains are tabled per control sample when the controller is built; the update copies row k
into the impedance before the cascade runs.

Foot placement (``foot_placement=True``): a stance leg holds the pelvis where the plan puts it
*relative to that foot*, so a stance foot that stands ``e`` off its planned foothold carries the
pelvis, and with it the next foothold, ``e`` off the plan; left alone the errors of the steps add
up over the walk. At each lift-off the swing foot's target is shifted by ``-e`` of the stance
foot (blended in over the swing with the minimum-jerk profile, and out again over ``fade_s``
after touch-down, when the new stance leg brings the pelvis back to the plan; no step in the
reference), so it lands on its planned foothold. Where a foot stands is odometry from the joint
encoders and the foot IMUs (the foot's pitch: a sole a degree off level moves the hip 15 mm):
``fade_s / 2`` after a touch-down, with both feet on the floor, the new foot's ankle is at
``x_other + FK(q_other) - FK(q_new)`` (FK: the hip's x from the ankle).

Swing in the stance foot's frame (``swing_from_stance=True``, with foot placement): the swing leg's
reference is solved from where the hip *is* (x, height and pelvis pitch by the same odometry: the stance
foot's IMU and the stance leg's encoders) rather than from where the plan puts it, so the swing foot
follows its planned path over the floor and lands at the planned instant and foothold even when the pelvis
is a little ahead, behind or pitched (a pelvis pitched 1 deg puts a swing foot 0.2 m ahead of the hip
about 4 mm lower: with the plan's landing speed of about 0.2 m/s, 20 ms early). It is blended in over the
first half of the swing; at touch-down its difference from the plan-frame reference is frozen and blended
out (minimum-jerk) over the planned double support, so that the new stance leg holds the pelvis to the plan
by the time the trailing foot lifts off (blended out over ``fade_s`` instead, the new stance leg holds the
pelvis where it landed for most of its first half: the pelvis then runs 13-26 mm ahead of the plan and the
centre of pressure with it).

"""

from __future__ import annotations

import numpy as np

from ...errors import check
from ..control.cascade import ExoController
from .ik import leg_ik

__all__ = ["WalkGains", "WalkController", "gain_tables", "MAX_SHIFT"]

MAX_SHIFT = 0.05
"""Largest foot-placement correction of one step, m."""


class WalkGains:
    """Joint impedance of a stance and a swing leg (hip, knee, ankle).

    Parameters
    ----------
    stance_stiffness, swing_stiffness : sequence of 3 floats
        N m/rad.
    stance_damping, swing_damping : sequence of 3 floats
        N m s/rad.
    blend_s : float
        Raised-cosine blend between the two at each planned lift-off and touch-down, s.
    """

    def __init__(
        self,
        stance_stiffness=(1000.0, 1000.0, 2000.0),
        stance_damping=(80.0, 60.0, 40.0),
        swing_stiffness=(400.0, 400.0, 200.0),
        swing_damping=(60.0, 30.0, 6.0),
        blend_s: float = 0.05,
    ):
        self.stance_stiffness = np.asarray(stance_stiffness, float)
        self.stance_damping = np.asarray(stance_damping, float)
        self.swing_stiffness = np.asarray(swing_stiffness, float)
        self.swing_damping = np.asarray(swing_damping, float)
        self.blend_s = float(blend_s)
        tables = {
            "stance_stiffness": self.stance_stiffness,
            "stance_damping": self.stance_damping,
            "swing_stiffness": self.swing_stiffness,
            "swing_damping": self.swing_damping,
        }
        for name, a in tables.items():
            check(
                a.shape == (3,) and bool(np.all(np.isfinite(a) & (a >= 0))),
                f"--{name.replace('_', '-')}",
                a.tolist(),
                "three numbers >= 0 for hip, knee, ankle",
            )
        check(0 <= self.blend_s <= 0.3, "WalkGains.blend_s", self.blend_s, "seconds in [0, 0.3]")


def gain_tables(plan, gains: WalkGains):
    """``(K, B)``, each (n_ctrl, 6): the gains of every control sample from the plan's stance flags."""
    n = len(plan.q_ref)
    tc = np.arange(n) / plan.rate_hz
    idx = np.minimum(np.searchsorted(plan.t, tc, side="right") - 1, len(plan.t) - 1)
    st = plan.stance[idx].astype(float)  # (n, 2)
    if gains.blend_s > 0:
        w = max(1, int(round(gains.blend_s * plan.rate_hz)))
        kern = 0.5 - 0.5 * np.cos(2 * np.pi * (np.arange(w) + 0.5) / w)
        kern /= kern.sum()
        pad = np.pad(st, ((w, w), (0, 0)), mode="edge")
        st = np.column_stack([np.convolve(pad[:, leg], kern, mode="same")[w:-w] for leg in (0, 1)])
    K = np.zeros((n, 6))
    B = np.zeros((n, 6))
    for leg in (0, 1):
        s = st[:, leg : leg + 1]
        K[:, 3 * leg : 3 * leg + 3] = s * gains.stance_stiffness + (1 - s) * gains.swing_stiffness
        B[:, 3 * leg : 3 * leg + 3] = s * gains.stance_damping + (1 - s) * gains.swing_damping
    return np.ascontiguousarray(K), np.ascontiguousarray(B)


class WalkController(ExoController):
    """:class:`~seasim.exo.control.cascade.ExoController` in mode ``"impedance"`` with per-sample gains.

    Parameters
    ----------
    model, data, exo, inner
        As for :class:`ExoController`.
    plan : seasim.exo.walking.plan.WalkPlan
        Reference ``q_ref``, ``qd_ref``, ``tau_ff`` and the stance flags.
    gains : WalkGains
    f_max, world, log_sensors, n_log
        As for :class:`ExoController`.
    swing_from_stance : bool
        With ``foot_placement``: solve the swing leg's reference from the hip's odometry (module docstring).
    """

    kind = "walk"

    def __init__(
        self,
        model,
        data,
        exo,
        inner,
        plan,
        gains: WalkGains,
        f_max=2600.0,
        world=None,
        log_sensors=(),
        n_log: int = 0,
        foot_placement: bool = False,
        geometry=None,
        base_height: float | None = None,
        ankle_max: float = np.inf,
        fade_s: float = 0.3,
        foot_imu_adr=None,
        swing_from_stance: bool = True,
    ):
        self.K_table, self.B_table = gain_tables(plan, gains)
        self.foot_placement = bool(foot_placement)
        q_ref = plan.q_ref.copy() if self.foot_placement else plan.q_ref
        super().__init__(
            model,
            data,
            exo,
            inner,
            self.K_table[0],
            self.B_table[0],
            q_ref,
            plan.qd_ref,
            plan.tau_ff,
            "impedance",
            f_max,
            world,
            log_sensors,
            n_log,
        )
        self._last = len(self.K_table) - 1
        self.placements: list = []  # (t0, leg, shift m, landed x m) per step, for the record
        if self.foot_placement:
            check(
                geometry is not None and base_height is not None and foot_imu_adr is not None,
                "foot_placement",
                True,
                "the leg geometry, the pelvis base height and the foot IMUs",
            )
            self._imu = np.asarray(foot_imu_adr, np.intp)
            check(0.05 <= fade_s <= 1.0, "fade_s", fade_s, "seconds in [0.05, 1]")
            self.plan, self.geom, self.base_height, self.ankle_max = (
                plan,
                geometry,
                float(base_height),
                float(ankle_max),
            )
            r = plan.rate_hz
            self._events = [
                (int(np.ceil(s.t0 * r)), int(np.floor(s.t1 * r)), int(np.floor((s.t1 + fade_s) * r)), s)
                for s in plan.swings
            ]
            self._next = 0
            self._active = []
            self.foot_est = plan.feet[0, :, 0].copy()  # ankle x of each foot by odometry, m
            self._dt_plan = float(plan.t[1] - plan.t[0])
            self.swing_from_stance = bool(swing_from_stance)
            ds = (0.5 - plan.gait.swing_fraction) * plan.gait.period_s
            self._k_land = max(1.0, ds * r)  # the landing correction fades over the double support

    def _hip_dx(self, leg: int) -> float:
        """Hip x from the ankle of leg ``leg`` with its foot level (forward kinematics of the encoders)."""
        return self._hip_from(leg)[0]

    def _hip_from(self, leg: int):
        """(dx, dz, pitch): the hip relative to the ankle of leg ``leg`` and the pelvis pitch, by odometry
        (forward kinematics of that leg's encoders from its foot's IMU pitch), m, m, rad."""
        q = self.q[3 * leg : 3 * leg + 3]
        a = self._imu[leg]
        sd = self.sensordata
        a_f = 2.0 * np.arctan2(sd[a + 2], sd[a])  # foot pitch about +y from its IMU
        a_s = a_f + float(q[2])
        a_t = a_s - float(q[1])
        g = self.geom
        return (
            g.shank * np.sin(a_s) + g.thigh * np.sin(a_t),
            g.shank * np.cos(a_s) + g.thigh * np.cos(a_t),
            a_t + float(q[0]),
        )

    def _place(self, k: int) -> None:
        p = self.plan
        while self._next < len(self._events) and self._events[self._next][0] <= k:
            k0, k1, k2, s = self._events[self._next]
            self._next += 1
            stance = 1 - s.leg
            i = min(int(k0 / p.rate_hz / self._dt_plan), len(p.t) - 1)
            shift = float(np.clip(self.foot_est[stance] - p.feet[i, stance, 0], -MAX_SHIFT, MAX_SHIFT))
            self._active.append([k0, k1, k2, s, shift, False])
            self.placements.append([k0 / p.rate_hz, s.leg, shift, None])
        keep = []
        self.sensordata.take(self.q_adr, out=self.q, mode="clip")
        for item in self._active:
            k0, k1, k2, s, shift, measured = item[:6]
            if k > k2:
                continue
            keep.append(item)
            if not measured and k >= (k1 + k2) // 2:  # both feet down: where did it land?
                other = 1 - s.leg
                self.foot_est[s.leg] = self.foot_est[other] + self._hip_dx(other) - self._hip_dx(s.leg)
                item[5] = True
                for rec in self.placements:
                    if rec[0] == k0 / p.rate_hz and rec[1] == s.leg:
                        rec[3] = float(self.foot_est[s.leg])
            if k <= k1:
                u = (k - k0) / max(k1 - k0, 1)
                g = u * u * u * (10 - 15 * u + 6 * u * u)
            else:
                u = (k - k1) / max(k2 - k1, 1)
                g = 1.0 - u * u * u * (10 - 15 * u + 6 * u * u)
            t = k / p.rate_hz
            f = t / self._dt_plan
            i = min(int(f), len(p.t) - 2)
            f -= i
            px = p.pelvis[i, 0] + f * (p.pelvis[i + 1, 0] - p.pelvis[i, 0])
            ax0 = p.feet[i, s.leg, 0] + f * (p.feet[i + 1, s.leg, 0] - p.feet[i, s.leg, 0])
            az = p.feet[i, s.leg, 1] + f * (p.feet[i + 1, s.leg, 1] - p.feet[i, s.leg, 1])
            qh, qk, qa = leg_ik(
                self.geom, px, self.base_height + p.pelvis[i, 1], p.pelvis[i, 2], ax0 - shift * g, az, clamp=True
            )
            qr = np.array([qh, qk, qa], float)
            if self.swing_from_stance:
                if k <= k1:
                    other = 1 - s.leg
                    dx, dz, pitch = self._hip_from(other)
                    oz = p.feet[i, other, 1] + f * (p.feet[i + 1, other, 1] - p.feet[i, other, 1])
                    qm = np.array(
                        leg_ik(self.geom, self.foot_est[other] + dx, oz + dz, pitch, ax0, az, clamp=True), float
                    )
                    uw = min(2.0 * u, 1.0)
                    dq = (qm - qr) * (uw * uw * uw * (10 - 15 * uw + 6 * uw * uw))
                    if len(item) == 6:
                        item.append(dq)
                    else:
                        item[6] = dq
                else:
                    v = min((k - k1) / self._k_land, 1.0)
                    dq = item[6] * (1.0 - v * v * v * (10 - 15 * v + 6 * v * v))
                qr += dq
            if k < k1:
                qr[2] = min(qr[2], self.ankle_max)
            self.q_ref[k, 3 * s.leg : 3 * s.leg + 3] = qr
        self._active = keep

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample: the gains of sample k, then the cascade of :meth:`ExoController.update`."""
        k = self.k if self.k < self._last else self._last
        np.copyto(self.K, self.K_table[k])
        np.copyto(self.B, self.B_table[k])
        if self.foot_placement and self.k <= self._last:
            self._place(self.k)
        super().update(v, out)
