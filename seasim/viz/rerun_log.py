"""Rerun recordings of a run: the 3D scene and every SEA's signals on a ``sim_time`` timeline.

Entity paths:

- ``world/<body>/<geom>``: each body's geometry (boxes, spheres, ellipsoids, cylinders,
  capsules, meshes), logged once (static) in the body's frame;
- ``world/<body>``: the body's pose, a :class:`rerun.Transform3D` per video frame (bodies welded
  to the world: once, static);
- ``world/tendons/<tendon>``: spatial tendons (the bench's springs) as line strips per frame;
- ``sea/<sea>/<signal>``: trace column ``<sea>/<signal>_<unit>`` as scalars, plus
  ``sea/<sea>/spring_deflection`` (x_m - x_l, m); an SEA is a prefix with an ``F_l_N`` column.
  Other columns with a prefix (``sensor/...``) go to ``<prefix>/<signal>``. A scenario with
  several traces gets one child per trace: ``sea/<sea>/<signal>/<trace>``.

Poses are copied into growing arrays by :class:`RerunSink` while the run goes on and sent with
``send_columns`` afterwards (or in batches of a second of frames when streaming live); the
traces, already in memory, are sent whole. A blueprint puts the 3D view beside force, position
and motor/controller panels.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from contextlib import ExitStack
from pathlib import Path

import mujoco
import numpy as np

from ..atomic import atomic_path
from ..errors import SeasimError

__all__ = ["RerunSink", "rerun_executable", "verify_recording", "signal_path", "decimation", "UNITS", "TIMELINE"]

TIMELINE = "sim_time"
"""Name of the timeline (simulated time, seconds)."""

UNITS = ("m_per_s", "rad_per_s", "N_m", "Nm", "rad", "N", "m", "s")
"""Unit suffixes of trace column names, longest first."""

_GEOM = mujoco.mjtGeom


def rerun_executable() -> str | None:
    """The ``rerun`` command of this Python environment (next to the interpreter), else on PATH."""
    here = Path(sys.executable).parent / ("rerun.exe" if os.name == "nt" else "rerun")
    return str(here) if here.exists() else shutil.which("rerun")


def verify_recording(path: os.PathLike) -> None:
    """Check a rerun recording (``rerun rrd verify``: it loads and its footer is there); our error if not.

    Without the ``rerun`` command only the file's magic number is checked.
    """
    path = Path(path)
    with open(path, "rb") as f:
        head = f.read(4)
    if head != b"RRF2":
        raise SeasimError(
            "--rerun-save",
            str(path),
            "a path on a disk with room for the recording "
            f"(the file written is not a complete rerun recording: {path.stat().st_size} bytes)",
        )
    exe = rerun_executable()
    if exe is None:
        return
    try:
        res = subprocess.run([exe, "rrd", "verify", str(path)], capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise SeasimError("--rerun-save", str(path), f"a recording rerun can verify ({exc})") from None
    if res.returncode != 0:
        why = " ".join((res.stderr or res.stdout).split())[:200]
        raise SeasimError("--rerun-save", str(path), f"a complete rerun recording (rerun rrd verify: {why})")


def signal_path(column: str) -> tuple[str, str, str] | None:
    """``"knee_l/F_l_N"`` -> ``("knee_l", "F_l", "N")``; None for columns that are not per SEA."""
    if "/" not in column:
        return None
    sea, signal = column.split("/", 1)
    for unit in UNITS:
        if signal.endswith("_" + unit):
            return sea, signal[: -len(unit) - 1], unit
    return sea, signal, ""


def _rgba(rgba) -> np.ndarray:
    return np.clip(np.round(np.asarray(rgba) * 255), 0, 255).astype(np.uint8)


def _xyzw(wxyz) -> np.ndarray:
    q = np.asarray(wxyz, float)
    return q[..., [1, 2, 3, 0]]


def _name(model, kind, i: int, fallback: str) -> str:
    import rerun as rr

    return rr.escape_entity_path_part(mujoco.mj_id2name(model, kind, i) or f"{fallback}{i}")


FLOOR_HALF_M = 2.0
"""Half-size of an infinite floor plane drawn in rerun, m."""


def _shape(model, g: int):
    """The rerun archetype of geom ``g`` in its own frame, or None (height fields). A plane (the floor) is
    a thin box of its size (an infinite one, size 0: 2 m either way), its top face at the plane."""
    import rerun as rr

    t, size = model.geom_type[g], model.geom_size[g]
    mat = model.geom_matid[g]
    color = _rgba(model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[g])
    if t == _GEOM.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[size], colors=[color], fill_mode="solid")
    if t == _GEOM.mjGEOM_SPHERE:
        return rr.Ellipsoids3D(half_sizes=[[size[0]] * 3], colors=[color], fill_mode="solid")
    if t == _GEOM.mjGEOM_ELLIPSOID:
        return rr.Ellipsoids3D(half_sizes=[size], colors=[color], fill_mode="solid")
    if t == _GEOM.mjGEOM_CYLINDER:
        return rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], colors=[color], fill_mode="solid")
    if t == _GEOM.mjGEOM_CAPSULE:  # rerun's capsule runs from the origin along +z
        return rr.Capsules3D(
            lengths=[2 * size[1]], radii=[size[0]], translations=[[0, 0, -size[1]]], colors=[color], fill_mode="solid"
        )
    if t == _GEOM.mjGEOM_PLANE:
        half = [size[0] or FLOOR_HALF_M, size[1] or FLOOR_HALF_M, 0.001]
        return rr.Boxes3D(half_sizes=[half], centers=[[0, 0, -0.001]], colors=[color], fill_mode="solid")
    if t == _GEOM.mjGEOM_MESH:
        m = model.geom_dataid[g]
        v0, nv = model.mesh_vertadr[m], model.mesh_vertnum[m]
        f0, nf = model.mesh_faceadr[m], model.mesh_facenum[m]
        return rr.Mesh3D(
            vertex_positions=model.mesh_vert[v0 : v0 + nv],
            triangle_indices=model.mesh_face[f0 : f0 + nf],
            albedo_factor=color,
        )
    return None


class RerunSink:
    """Frame sink of :class:`seasim.viz.render.FrameClock` that records a rerun recording.

    Parameters
    ----------
    app_id : str
        Rerun application id.
    save_path : path, optional
        ``.rrd`` file, written under a temporary name and renamed when complete.
    live : bool
        Spawn a rerun viewer and stream to it (needs a desktop session).
    """

    def __init__(self, app_id: str, save_path=None, live: bool = False, rate_hz: float | None = None):
        import rerun as rr

        self.rate_hz = rate_hz  # signal samples per second sent (None: every trace sample)

        self.live, self.save_path = live, Path(save_path) if save_path is not None else None
        self._stack = ExitStack()
        self.rec = rr.RecordingStream(app_id, send_properties=True)
        sinks = []
        if live:
            if sys.platform.startswith("linux") and not (
                os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
            ):
                raise SeasimError(
                    "--rerun",
                    True,
                    "a desktop session (DISPLAY or WAYLAND_DISPLAY set); "
                    "without one record with --rerun-save PATH.rrd and open it with `rerun PATH.rrd`",
                )
            exe = rerun_executable()
            if exe is None:
                raise SeasimError("--rerun", True, "a rerun viewer on PATH (pip install rerun-sdk)")
            rr.spawn(connect=False, executable_path=exe, recording=self.rec)
            sinks.append(rr.GrpcSink())
        self._memory = None
        if self.save_path is not None and not live:
            self._memory = self.rec.memory_recording()  # written by us, checked, then renamed
        elif self.save_path is not None:
            tmp = self._stack.enter_context(
                atomic_path(self.save_path, suffix=".rrd", verify=verify_recording, field="--rerun-save")
            )
            sinks.append(rr.FileSink(str(tmp)))
        if sinks:
            self.rec.set_sinks(*sinks)
        self.frames = 0
        self._sent = 0
        self._batch = 30 if live else None
        self.model = None
        self.extra_panels: dict[str, list[str]] = {}
        """Panel title -> entity paths of time series a scenario sent itself (e.g. cuff forces [N])."""

    # ----------------------------------------------------------- during the run
    def start(self, model, data) -> None:
        """Log the geometry once and prepare the pose buffers (bodies that move, tendons)."""
        import rerun as rr

        self.model = model
        rec = self.rec
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        body_path = ["world"] + [
            f"world/{_name(model, mujoco.mjtObj.mjOBJ_BODY, b, 'body')}" for b in range(1, model.nbody)
        ]
        for g in range(model.ngeom):
            if model.geom_group[g] > 2 or model.geom_rgba[g, 3] == 0:
                continue
            shape = _shape(model, g)
            if shape is None:
                continue
            path = f"{body_path[model.geom_bodyid[g]]}/{_name(model, mujoco.mjtObj.mjOBJ_GEOM, g, 'geom')}"
            rec.log(
                path,
                rr.Transform3D(translation=model.geom_pos[g], quaternion=_xyzw(model.geom_quat[g])),
                shape,
                static=True,
            )
        moving = [b for b in range(1, model.nbody) if model.body_weldid[b] != 0 or model.body_mocapid[b] >= 0]
        for b in range(1, model.nbody):
            if b not in moving:
                rec.log(
                    body_path[b], rr.Transform3D(translation=data.xpos[b], quaternion=_xyzw(data.xquat[b])), static=True
                )
        self._bodies = np.array(moving, int)
        self._body_paths = [body_path[b] for b in moving]
        wraps = [(t, model.tendon_adr[t], model.tendon_num[t]) for t in range(model.ntendon)]
        self._tendons = [
            t for t, adr, num in wraps if not np.any(model.wrap_type[adr : adr + num] == mujoco.mjtWrap.mjWRAP_JOINT)
        ]
        self._tendon_paths = [
            f"world/tendons/{_name(model, mujoco.mjtObj.mjOBJ_TENDON, t, 'tendon')}" for t in self._tendons
        ]
        self._tendon_pts = [max(2, int(data.ten_wrapnum[t])) for t in self._tendons]
        for t, path in zip(self._tendons, self._tendon_paths):
            rec.log(
                path,
                rr.LineStrips3D.from_fields(radii=[model.tendon_width[t]], colors=[_rgba(model.tendon_rgba[t])]),
                static=True,
            )
        self._alloc(256)

    def _alloc(self, cap: int) -> None:
        nb = len(self._bodies)
        old = getattr(self, "_t", None)
        t, pos, quat = np.zeros(cap), np.zeros((cap, nb, 3)), np.zeros((cap, nb, 4))
        strips = [np.zeros((cap, n, 3)) for n in self._tendon_pts]
        if old is not None:
            k = self.frames
            t[:k], pos[:k], quat[:k] = self._t[:k], self._pos[:k], self._quat[:k]
            for new, prev in zip(strips, self._strips):
                new[:k] = prev[:k]
        self._t, self._pos, self._quat, self._strips = t, pos, quat, strips

    def frame(self, model, data, loop) -> None:
        """Copy this frame's body poses and tendon paths (``mj_forward`` already called)."""
        k = self.frames
        if k == len(self._t):
            self._alloc(2 * k)
        self._t[k] = data.time
        self._pos[k] = data.xpos[self._bodies]
        self._quat[k] = data.xquat[self._bodies][:, [1, 2, 3, 0]]
        points = data.wrap_xpos.reshape(-1, 3)
        for strip, t, n in zip(self._strips, self._tendons, self._tendon_pts):
            adr, num = data.ten_wrapadr[t], min(int(data.ten_wrapnum[t]), n)
            strip[k, :num] = points[adr : adr + num]
            strip[k, num:] = strip[k, num - 1] if num else 0.0
        self.frames += 1
        if self._batch and self.frames - self._sent >= self._batch:
            self._send_poses()

    def _send_poses(self) -> None:
        import rerun as rr

        a, b = self._sent, self.frames
        if b <= a:
            return
        index = [rr.TimeColumn(TIMELINE, duration=self._t[a:b])]
        for j, path in enumerate(self._body_paths):
            self.rec.send_columns(
                path,
                indexes=index,
                columns=rr.Transform3D.columns(translation=self._pos[a:b, j], quaternion=self._quat[a:b, j]),
            )
        for strip, path in zip(self._strips, self._tendon_paths):
            self.rec.send_columns(path, indexes=index, columns=rr.LineStrips3D.columns(strips=strip[a:b]))
        self._sent = b

    # ------------------------------------------------------------- after the run
    def finish(self, traces: dict) -> list[Path]:
        """Send the remaining poses, the traces and the blueprint; close the file."""
        self._send_poses()
        panels = self._send_traces(traces)
        self.rec.send_blueprint(_blueprint(panels, has_scene=self.model is not None, extra=self.extra_panels))
        try:
            self.rec.flush(timeout_sec=30.0)
        except RuntimeError as exc:  # the live viewer went away: the file is still complete
            print(f"seasim: warning: rerun viewer: {exc}", file=sys.stderr)
        if self._memory is not None:
            data = self._memory.drain_as_bytes()
            self.rec.disconnect()
            with atomic_path(self.save_path, suffix=".rrd", verify=verify_recording, field="--rerun-save") as tmp:
                with open(tmp, "wb") as f:
                    f.write(data)
        else:
            self.rec.disconnect()
        self._stack.close()
        return [self.save_path] if self.save_path is not None else []

    def abort(self) -> None:
        """Stop recording and delete the unfinished file."""
        try:
            self.rec.disconnect()
        finally:
            self._stack.__exit__(RuntimeError, RuntimeError("aborted"), None)

    def _send_traces(self, traces: dict) -> dict[str, list[str]]:
        """Scalars of every per-SEA column; returns entity paths by panel (forces, positions, other)."""
        import rerun as rr

        panels: dict[str, list[str]] = {"forces": [], "positions": [], "other": []}
        several = len(traces) > 1
        for trace_name, trace in traces.items():
            cols = dict(trace.columns)
            seas = sorted({c.split("/", 1)[0] for c in cols if c.endswith("/F_l_N") and c.count("/") == 1})
            for sea in seas:
                if f"{sea}/x_m_m" in cols and f"{sea}/x_l_m" in cols:
                    cols[f"{sea}/spring_deflection_m"] = cols[f"{sea}/x_m_m"] - cols[f"{sea}/x_l_m"]
            keep = decimation(trace.t, self.rate_hz)
            index = [rr.TimeColumn(TIMELINE, duration=np.asarray(trace.t, float)[keep])]
            for column, values in cols.items():
                parts = signal_path(column)
                if parts is None:
                    continue
                sea, signal, unit = parts
                base = "/".join(rr.escape_entity_path_part(p) for p in (sea, *signal.split("/")))
                base = f"sea/{base}" if sea in seas else base
                path = f"{base}/{rr.escape_entity_path_part(trace_name)}" if several else base
                label = f"{signal} [{unit.replace('_per_', '/')}]" if unit else signal
                self.rec.log(path, rr.SeriesLines(names=label + (f" {trace_name}" if several else "")), static=True)
                self.rec.send_columns(
                    path, indexes=index, columns=rr.Scalars.columns(scalars=np.asarray(values, float)[keep])
                )
                panel = "forces" if unit == "N" else "positions" if unit == "m" else (unit or "other")
                if sea in seas and f"/{base}/**" not in panels.setdefault(panel, []):
                    panels[panel].append(f"/{base}/**")
        return panels


def decimation(t, rate_hz: float | None) -> slice:
    """The samples of times ``t`` (uniform) sent at about ``rate_hz`` per second (None: all of them)."""
    if rate_hz is None or len(t) < 2:
        return slice(None)
    step = max(1, int(round(1.0 / ((float(t[-1]) - float(t[0])) / (len(t) - 1)) / rate_hz)))
    return slice(None, None, step)


def _blueprint(panels: dict[str, list[str]], has_scene: bool = True, extra: dict | None = None):
    """3D view on the left, force / position / motor-and-controller time series on the right, then the
    ``extra`` panels (title -> entity paths, one unit each)."""
    import rerun.blueprint as rrb

    titles = {"forces": "Forces [N]", "positions": "Positions [m]", "other": "Controller state (no unit)"}
    # one panel per unit: a panel never mixes units
    series = [
        rrb.TimeSeriesView(name=titles.get(k, f"[{k.replace('_per_', '/')}]"), origin="/sea", contents=v)
        for k, v in panels.items()
        if v
    ]
    series += [rrb.TimeSeriesView(name=k, origin="/", contents=v) for k, v in (extra or {}).items() if v]
    right = rrb.Vertical(*series) if series else None
    if has_scene and right is not None:
        layout = rrb.Horizontal(rrb.Spatial3DView(name="SEA", origin="/world"), right, column_shares=[3, 2])
    elif has_scene:
        layout = rrb.Spatial3DView(name="SEA", origin="/world")
    else:
        layout = right if right is not None else rrb.Vertical()
    return rrb.Blueprint(layout, collapse_panels=False)
