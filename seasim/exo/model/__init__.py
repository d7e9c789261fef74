"""The exo as a model: the person and cuffs, options, the build (the URDF robot + the person), poses,
the shipped exo and ``--model DIR`` (see :mod:`seasim.exo`)."""

__all__: list[str] = []
