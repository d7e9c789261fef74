"""Speed: the measurements behind ``seasim bench`` (:mod:`.bench`)."""

from .bench import DEFAULT_RATE_HZ, KEYS, TARGETS, run_bench

__all__ = ["run_bench", "KEYS", "TARGETS", "DEFAULT_RATE_HZ"]
