"""Force arrows in a run's rerun recording (e.g. the ground reaction force at each foot).

:func:`log_force_arrows` finds the :class:`~seasim.viz.rerun_log.RerunSink` among a run's
observers (the ``FrameClock`` that :class:`~seasim.viz.render.Visualisation` built) and sends one
:class:`rerun.Arrows3D` per entity on the ``sim_time`` timeline: origin at the point of
application, vector = force x ``scale``. Without a rerun sink it does nothing. Call it after the
run, before the recording is finished (a scenario's ``run`` does).
"""

from __future__ import annotations

import numpy as np

from .rerun_log import TIMELINE, RerunSink

__all__ = ["rerun_sinks", "log_force_arrows", "log_force_magnitudes"]


def rerun_sinks(observers) -> list:
    """The :class:`RerunSink` objects among the sinks of ``observers``."""
    return [s for o in observers for s in getattr(o, "sinks", ()) if isinstance(s, RerunSink)]


def log_force_arrows(observers, t, arrows: dict, scale: float = 1e-3, color=(230, 80, 40)) -> int:
    """Send ``arrows`` (entity path -> (origins (n, 3) m, forces (n, 3) N)) at times ``t`` (n,) s.

    Returns the number of recordings written to (0: no rerun output was asked).
    """
    import rerun as rr

    sinks = rerun_sinks(observers)
    t = np.asarray(t, float)
    for sink in sinks:
        index = [rr.TimeColumn(TIMELINE, duration=t)]
        for path, (origins, forces) in arrows.items():
            o = np.nan_to_num(np.asarray(origins, float))
            v = np.nan_to_num(np.asarray(forces, float)) * scale
            sink.rec.log(path, rr.Arrows3D.from_fields(colors=[color], radii=[0.008]), static=True)
            sink.rec.send_columns(path, indexes=index, columns=rr.Arrows3D.columns(origins=o, vectors=v))
    return len(sinks)


def log_force_magnitudes(observers, t, arrows: dict, panel: str) -> int:
    """Send the magnitude of each force of ``arrows`` (as :func:`log_force_arrows`) as a time series at
    ``<entity path>/magnitude`` and show them in one time-series panel titled ``panel`` (in newtons).

    Returns the number of recordings written to.
    """
    import rerun as rr

    sinks = rerun_sinks(observers)
    t = np.asarray(t, float)
    for sink in sinks:
        index = [rr.TimeColumn(TIMELINE, duration=t)]
        paths = []
        for path, (_, forces) in arrows.items():
            mag = np.linalg.norm(np.nan_to_num(np.asarray(forces, float)), axis=1) if len(t) else np.zeros(0)
            name = f"{path}/magnitude"
            sink.rec.log(name, rr.SeriesLines(names=f"{path.rsplit('/', 1)[-1]} [N]"), static=True)
            sink.rec.send_columns(name, indexes=index, columns=rr.Scalars.columns(scalars=mag))
            paths.append(name)
        sink.extra_panels.setdefault(panel, []).extend(paths)
    return len(sinks)
