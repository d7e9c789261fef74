"""The video's signal panel and sky: what a frame shows besides the 3D scene.

:func:`signal_table` reads, as the hardware would, per SEA the joint angle q against its reference
q_ref (an exo joint controller's table, when the run has one), the spring force F_l (spring sensor and
calibrated stiffness) against its reference F_ref, and the motor force F_m (and the disturbance w
when nonzero). :func:`draw_panel` prints that table into a strip below the 3D view, so it never
covers the subject; :func:`paint_sky` fills the pixels where nothing was drawn (depth at the far
plane) with a sky gradient, so the horizon is not a black void.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..model import names as N

__all__ = ["signal_table", "layout", "draw_panel", "panel_height", "paint_sky", "SKY_TOP", "SKY_HORIZON", "PAD"]

SKY_TOP = np.array([0.40, 0.60, 0.85])
"""Sky colour at the top of the view (RGB in [0, 1])."""
SKY_HORIZON = np.array([0.86, 0.90, 0.95])
"""Sky colour at the bottom of the view."""
PAD = 6
"""Padding around the panel's text, pixels."""
_GAP = 14
"""Space between the panel's columns, pixels."""


def signal_table(data, loop) -> tuple[str, list[list[str]]]:
    """``(title, rows)``: the time and units line, and a table (header row first) of the per-SEA signals."""
    ch = loop.ch
    k = max(0, int((data.time - loop.t0) * loop.rate_hz + 1e-6))
    F_l = -ch.spring_stiffness * data.sensordata[ch.sensor_adr(loop.model, N.SPRING_POS)]
    F_m, w = data.ctrl[ch.motor_ids], data.ctrl[ch.disturbance_ids]
    jc = loop.ctrl.joint_control()  # the Controller protocol's member: None but for a joint cascade
    header, cols, fmt = ["SEA"], [], []
    if jc is not None:
        q = data.sensordata[jc.q_adr]
        q_ref = jc.q_ref[min(k, len(jc.q_ref) - 1)]
        row = min(max(k - 1, 0), jc.n_log - 1) if jc.n_log else -1
        F_ref = jc.log_F_ref[row] if row >= 0 else jc.F_ref
        header += ["q", "q_ref", "F_l", "F_ref"]
        cols += [np.degrees(q), np.degrees(q_ref), F_l, F_ref]
        fmt += ["%.1f", "%.1f", "%.0f", "%.0f"]
        units = "angles [deg], forces [N]"
    else:
        ref_row = loop.ref_table[min(k, len(loop.ref_table) - 1)] if len(loop.ref_names) else None
        header.append("F_l")
        cols.append(F_l)
        fmt.append("%.2f")
        for j, name in enumerate(loop.ref_names if ref_row is not None else ()):
            values = ref_row[j * ch.n : (j + 1) * ch.n]
            header.append(name if name.startswith("F") else f"{name} [mm]")
            cols.append(values if name.startswith("F") else 1e3 * values)
            fmt.append("%.2f" if name.startswith("F") else "%.3f")
        units = "forces [N]"
    header.append("F_m")
    cols.append(F_m)
    fmt.append("%.1f" if jc is None else "%.0f")
    if np.any(w):
        header.append("w")
        cols.append(w)
        fmt.append("%.1f")
    rows = [header] + [[name] + [_num(f, c[i]) for f, c in zip(fmt, cols)] for i, name in enumerate(ch.names)]
    return f"t = {data.time:.3f} s      {units}", rows


def _num(fmt: str, x) -> str:
    text = fmt % x
    return text[1:] if text.startswith("-") and not text.strip("-0.") else text  # no "-0"


def _width(con, text: str) -> int:
    widths = con.charWidth
    return int(sum(widths[ord(c)] if ord(c) < len(widths) else widths[ord("?")] for c in text))


def _line(con) -> int:
    return int(con.charHeight) + 3


def layout(con, rows: list[list[str]], width: int) -> tuple[int, int, list[int], int]:
    """``(blocks, columns, column widths, height)`` of the panel of ``rows`` in ``width`` pixels.

    The SEAs go into side-by-side blocks (two when there are more than three SEAs and they fit)
    so that the strip stays low; trailing columns (F_m, w) are dropped when even one block is too
    wide, the joint angles and forces (up to F_ref) never before the others."""
    ncol = len(rows[0])
    widths = [max(_width(con, r[j]) for r in rows) + _GAP for j in range(ncol)]
    n = len(rows) - 1
    for blocks in (2, 1) if n > 3 else (1,):
        for cols in range(ncol, 0, -1):
            if blocks * sum(widths[:cols]) + (blocks - 1) * _GAP <= width - 2 * PAD:
                per = -(-n // blocks)
                return blocks, cols, widths[:cols], (per + 2) * _line(con) + 2 * PAD
            if blocks == 2 and cols <= min(ncol, 5):
                break  # keep the angles and forces: one block
    return 1, 1, widths[:1], (n + 2) * _line(con) + 2 * PAD


def panel_height(con, rows: list[list[str]], width: int) -> int:
    """Pixels of the panel of the table ``rows`` (:func:`signal_table`) ``width`` pixels wide."""
    return layout(con, rows, width)[3]


def draw_panel(con, rect: mujoco.MjrRect, title: str, rows: list[list[str]]) -> None:
    """Print ``title`` and the table ``rows`` into ``rect``, a dark strip (one label per cell)."""
    mujoco.mjr_rectangle(rect, 0.08, 0.09, 0.11, 1.0)
    blocks, cols, widths, _ = layout(con, rows, rect.width)
    line = _line(con)
    top = rect.bottom + rect.height - PAD
    font = mujoco.mjtFont.mjFONT_NORMAL
    bg = (0.08, 0.09, 0.11, 1.0)
    mujoco.mjr_label(
        mujoco.MjrRect(rect.left + PAD, top - line, _width(con, title) + _GAP, line),
        font,
        title,
        *bg,
        0.95,
        0.95,
        0.95,
        con,
    )
    n = len(rows) - 1
    per = -(-n // blocks)
    x0 = rect.left + PAD
    for b in range(blocks):
        block = [rows[0]] + rows[1 + b * per : 1 + (b + 1) * per]
        for i, row in enumerate(block):
            y = top - (i + 2) * line
            x = x0
            colour = (0.65, 0.80, 1.0) if i == 0 else (0.95, 0.95, 0.95)
            for j in range(cols):
                mujoco.mjr_label(mujoco.MjrRect(x, y, widths[j], line), font, row[j], *bg, *colour, con)
                x += widths[j]
        x0 += sum(widths) + _GAP


def paint_sky(rgb: np.ndarray, depth: np.ndarray, rows: slice) -> None:
    """Fill the pixels of ``rgb`` (top row first) in ``rows`` where ``depth`` (same layout) is at the far
    plane and nothing was drawn (black) with a vertical gradient from :data:`SKY_TOP` to :data:`SKY_HORIZON`."""
    view = rgb[rows]
    # transparent geoms are drawn without depth: only the untouched (black) background is sky
    far = (depth[rows] >= 1.0 - 1e-7) & (view.max(axis=2) <= 2)
    if not far.any():
        return
    n = view.shape[0]
    s = np.linspace(0.0, 1.0, n)[:, None]
    colours = (255 * ((1 - s) * SKY_TOP + s * SKY_HORIZON)).astype(np.uint8)  # (n, 3)
    r, _ = np.nonzero(far)
    view[far] = colours[r]
