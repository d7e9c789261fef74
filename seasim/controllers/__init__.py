"""Runtime control laws: the PID, the force and impedance laws, and wrappers that compose around them.

:mod:`.pid` (the paper's PID with anti-windup), :mod:`.registry` (the one registry of controller
kinds), :mod:`.laws` (force / impedance laws as the runtime
runs them), :mod:`.faults` (real-device sensor faults wrapped around a controller) and
:mod:`.safety` (a latching safe-torque-off layer wrapped around a controller). Every one implements
:class:`seasim.runtime.Controller`.
"""

from .faults import FAULT_PRESETS, FaultyController, SensorFaults, parse_faults
from .laws import SCENARIO_RATE_HZ, ForceLaw, ImpedanceLaw
from .pid import PAPER_PID, PIDController, PIDGains, pid_discrete, pid_runtime_ss
from .registry import KINDS, ControllerKind, register, unregister
from .safety import REASONS, SafeController, SafetyLimits

__all__ = [
    "FAULT_PRESETS",
    "FaultyController",
    "SensorFaults",
    "parse_faults",
    "SCENARIO_RATE_HZ",
    "KINDS",
    "ControllerKind",
    "register",
    "unregister",
    "ForceLaw",
    "ImpedanceLaw",
    "PAPER_PID",
    "PIDController",
    "PIDGains",
    "pid_discrete",
    "pid_runtime_ss",
    "REASONS",
    "SafeController",
    "SafetyLimits",
]
