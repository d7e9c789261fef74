"""The error a controller raises inside the control callback, with the scenario time."""

from __future__ import annotations

from ..errors import PicklableError

__all__ = ["ControllerError"]


class ControllerError(PicklableError, RuntimeError):
    """A controller raised inside the control callback; the cause is chained."""

    def __init__(self, time: float, cause: BaseException):
        self.time = time
        super().__init__(f"controller failed at t = {time:.6f} s: {type(cause).__name__}: {cause}")
