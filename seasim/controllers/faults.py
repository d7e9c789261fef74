"""Real-device faults, injected between the sensors and the controller (seeded, off by default).

:class:`SensorFaults` describes what goes wrong; :class:`FaultyController` wraps any runtime
controller and applies the faults to what it sees and what it commands:

- potentiometer noise (Gaussian, metres of spring deflection);
- ADC quantisation of the deflection (``adc_bits`` over +-``adc_range_m``);
- a measurement delay of ``delay_samples`` control samples;
- a dropout: from ``dropout_start_s`` for ``dropout_duration_s`` the reading is stuck at its
  last value;
- a motor force limit ``f_max_N`` lower than the one designed for.

The force the controller sees stays F_l = K_s * deflection, computed from the faulty reading.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import SeasimError, check
from ..native.callback import NativeUpdate
from ..runtime import Controller, ControllerWrapper

__all__ = ["SensorFaults", "FaultyController", "FAULT_PRESETS", "parse_faults"]


@dataclass(frozen=True)
class SensorFaults:
    """Faults of one run; the defaults are a healthy device."""

    noise_std_m: float = 0.0
    """Standard deviation of the potentiometer noise, m of spring deflection."""

    adc_bits: int = 0
    """ADC resolution of the deflection reading, bits; 0 = ideal (no quantisation)."""

    adc_range_m: float = 0.03
    """ADC input range, +- m of deflection (readings beyond it clip)."""

    delay_samples: int = 0
    """Extra measurement delay, control samples (on top of the runtime's computation delay)."""

    dropout_start_s: float = math.inf
    """Time at which the reading freezes, s (inf = never)."""

    dropout_duration_s: float = 0.0
    """How long the reading stays frozen, s."""

    f_max_N: float = math.inf
    """Motor force limit actually available, N (inf = as designed)."""

    seed: int = 0
    """Seed of the noise generator."""

    def validate(self) -> "SensorFaults":
        check(
            math.isfinite(self.noise_std_m) and self.noise_std_m >= 0,
            "faults.noise_std_m",
            self.noise_std_m,
            "a standard deviation >= 0 m",
        )
        check(
            isinstance(self.adc_bits, int) and 0 <= self.adc_bits <= 32,
            "faults.adc_bits",
            self.adc_bits,
            "an integer number of bits in [0, 32] (0 = off)",
        )
        check(
            math.isfinite(self.adc_range_m) and self.adc_range_m > 0,
            "faults.adc_range_m",
            self.adc_range_m,
            "a range > 0 m",
        )
        check(
            isinstance(self.delay_samples, int) and 0 <= self.delay_samples <= 1000,
            "faults.delay_samples",
            self.delay_samples,
            "an integer in [0, 1000]",
        )
        check(
            isinstance(self.seed, int) and not isinstance(self.seed, bool) and self.seed >= 0,
            "faults.seed",
            self.seed,
            "an integer >= 0",
        )
        check(self.dropout_start_s >= 0, "faults.dropout_start_s", self.dropout_start_s, "a time >= 0 s")
        check(
            math.isfinite(self.dropout_duration_s) and self.dropout_duration_s >= 0,
            "faults.dropout_duration_s",
            self.dropout_duration_s,
            "a duration >= 0 s",
        )
        check(self.f_max_N > 0, "faults.f_max_N", self.f_max_N, "a force limit > 0 N")
        return self

    @property
    def active(self) -> bool:
        """True if any fault is on (the seed and the ADC range alone change nothing)."""
        return self != SensorFaults(seed=self.seed, adc_range_m=self.adc_range_m)

    def to_dict(self) -> dict:
        """Plain dict, infinities as None (JSON)."""
        return {k: (None if isinstance(v, float) and math.isinf(v) else v) for k, v in asdict(self).items()}


FAULT_PRESETS = {
    "none": SensorFaults(),
    "noise": SensorFaults(noise_std_m=2e-6),  # 0.16 N rms of F_l at K_s = 78.9 kN/m
    "adc8": SensorFaults(adc_bits=8, adc_range_m=0.03),  # 0.23 mm steps = 18.5 N of F_l
    "adc12": SensorFaults(adc_bits=12, adc_range_m=0.03),  # 14.6 um steps = 1.16 N of F_l
    "delay3": SensorFaults(delay_samples=3),  # 1.5 ms more at 2 kHz
    "dropout": SensorFaults(dropout_start_s=0.02, dropout_duration_s=0.01),
    "weak_motor": SensorFaults(f_max_N=200.0),
}
"""Named fault cases used by the reproduce tables and ``--faults``."""


_FIELDS = {f: t for f, t in SensorFaults.__annotations__.items()}


def parse_faults(text: str) -> SensorFaults:
    """``--faults`` text -> validated :class:`SensorFaults`.

    ``text`` is a preset name (:data:`FAULT_PRESETS`), or comma-separated ``key=value`` pairs of
    :class:`SensorFaults` fields, optionally after a preset: ``"delay3"``,
    ``"noise_std_m=5e-6,seed=3"``, ``"adc8,delay_samples=2"``.
    """
    text = str(text).strip()
    parts = [x.strip() for x in text.split(",")] if text else []
    check(
        bool(parts) and all(parts),
        "--faults",
        text,
        "a preset (" + ", ".join(FAULT_PRESETS) + ") or key=value pairs, e.g. noise_std_m=2e-6,seed=1",
    )
    base = SensorFaults()
    if "=" not in parts[0]:
        check(
            parts[0] in FAULT_PRESETS,
            "--faults",
            parts[0],
            "a preset: " + ", ".join(FAULT_PRESETS) + " (or key=value pairs)",
        )
        base = FAULT_PRESETS[parts.pop(0)]
    changes: dict[str, Any] = {}
    for part in parts:
        key, sep, value = part.partition("=")
        key = key.strip()
        check(bool(sep), "--faults", part, "key=value (after an optional preset name)")
        check(key in _FIELDS, "--faults", key, "a fault field: " + ", ".join(_FIELDS))
        kind = _FIELDS[key]
        try:
            changes[key] = int(value) if kind == "int" else float(value)
        except ValueError:
            raise SeasimError(f"faults.{key}", value, "an integer" if kind == "int" else "a number") from None
    return replace(base, **changes).validate()


class FaultyController(ControllerWrapper):
    """Wrap a runtime controller so that it sees a faulty potentiometer and drives a weaker motor.

    Parameters
    ----------
    inner : Controller
        Controller with ``inputs`` containing ``"F_l"``.
    faults : SensorFaults
    k_s : array_like
        Spring stiffness per SEA (N/m), to turn F_l into the deflection the ADC reads and back.
    dt : float
        Control period, s.
    """

    kind = "faults"

    def __init__(self, inner: Controller, faults: SensorFaults, k_s: ArrayLike, dt: float) -> None:
        super().__init__(inner)
        self.faults, self.dt = faults.validate(), float(dt)
        check("F_l" in inner.inputs, "controller inputs", inner.inputs, "a controller that reads F_l")
        self.inputs = inner.inputs
        self.j = inner.inputs.index("F_l")
        self.n = inner.n
        self.k_s = np.broadcast_to(np.asarray(k_s, float), (self.n,)).copy()
        self.rng = np.random.default_rng(faults.seed)
        self.noise = np.zeros(self.n)
        self.defl = np.zeros(self.n)
        self.held = np.zeros(self.n)
        self.ring = np.zeros((faults.delay_samples + 1, self.n))
        self.q = 2 * faults.adc_range_m / 2**faults.adc_bits if faults.adc_bits else 0.0
        self.k0 = int(math.floor(faults.dropout_start_s / dt)) if math.isfinite(faults.dropout_start_s) else -1
        self.k1 = self.k0 + int(round(faults.dropout_duration_s / dt))
        self.k = 0

    def reset(self) -> None:
        """Forget the inner controller's state, the delay line and the noise draws."""
        self.inner.reset()
        self.rng = np.random.default_rng(self.faults.seed)
        self.ring[:] = 0.0
        self.held[:] = 0.0
        self.k = 0

    def update(self, v: np.ndarray, out: np.ndarray) -> None:
        """One sample: corrupt F_l as the faulty sensor reads it (in ``v``), the inner law, the weaker motor."""
        f = self.faults
        d = self.defl
        np.divide(v[:, self.j], self.k_s, out=d)
        if f.noise_std_m:
            self.rng.standard_normal(out=self.noise)
            self.noise *= f.noise_std_m
            d += self.noise
        if self.q:
            np.clip(d, -f.adc_range_m, f.adc_range_m - self.q, out=d)
            d /= self.q
            np.round(d, out=d)
            d *= self.q
        if f.delay_samples:
            self.ring[self.k % len(self.ring)] = d
            d[:] = self.ring[(self.k + 1) % len(self.ring)] if self.k >= f.delay_samples else 0.0
        if self.k0 <= self.k < self.k1:
            d[:] = self.held
        else:
            self.held[:] = d
        np.multiply(d, self.k_s, out=v[:, self.j])
        self.inner.update(v, out)
        if math.isfinite(f.f_max_N):
            np.clip(out, -f.f_max_N, f.f_max_N, out=out)
        self.k += 1

    def native_update(self) -> NativeUpdate | str | None:
        """This wrapper as C for the native control loop (:func:`seasim.controllers.native.faults_update`),
        or a one-line reason why it runs on the Python path."""
        from .native import faults_update

        if type(self).update is not FaultyController.update:
            return f"{type(self).__name__} redefines update()"
        return faults_update(self)
