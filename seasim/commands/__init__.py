"""Subcommands of the ``seasim`` CLI, one module each (see :mod:`seasim.cli`)."""

__all__: list[str] = []
