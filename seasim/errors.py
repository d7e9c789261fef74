"""The one exception type seasim raises for user mistakes.

Every message names the offending field, the value given and what is allowed, so
that the CLI can print it as a single line (exit code 2) without a traceback.
"""

from __future__ import annotations

__all__ = ["SeasimError", "SimulationDiverged", "check"]


class SeasimError(ValueError):
    """A user mistake: bad parameter, option, file or name.

    Parameters
    ----------
    field : str
        Dotted name of the offending field (``"SEAParams.k_s"``, ``"--rate"``).
    value : object
        The value that was given.
    allowed : str
        Human-readable description of what is allowed.
    """

    def __init__(self, field: str, value: object, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {value!r} is invalid: allowed {allowed}")


class SimulationDiverged(RuntimeError):
    """The simulation left the physically meaningful range (NaN, Inf, MuJoCo warning).

    The partial trace is attached as :attr:`trace` so that nothing is lost.
    """

    def __init__(self, message: str, time: float, trace=None):
        self.time = time
        self.trace = trace
        super().__init__(f"simulation diverged at t = {time:.6f} s: {message}")


def check(ok: bool, field: str, value: object, allowed: str) -> None:
    """Raise :class:`SeasimError` unless ``ok``."""
    if not ok:
        raise SeasimError(field, value, allowed)
