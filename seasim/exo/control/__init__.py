"""Controlling the exo: the impedance cascade, the force loops, the safety limits and monitor, the drives,
the gait reference and the controller stack of a run (see :mod:`seasim.exo`)."""

__all__: list[str] = []
