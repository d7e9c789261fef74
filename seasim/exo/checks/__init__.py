"""Checks of the exo model and of its runs: locked-joint response and static torque, end stops, the
energy balance, floor contacts, MuJoCo warnings (see :mod:`seasim.exo`)."""

__all__: list[str] = []
