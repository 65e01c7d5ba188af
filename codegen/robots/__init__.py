"""Robot descriptions into mechanisms, and mechanisms into kernels (the entry is :mod:`.robot`).

common    the format-independent half: numbers, names, and the assembly of joints into a
          :class:`~screwgen.derivations.mechanism.Mechanism` (tree order, mimics, limits, snapping)
urdf      URDF, checked as urdfdom checks and for what it misses
poe       JSON product of exponentials
kernels   the kernels of a mechanism's frames, declared in the registry
target    the generated files' Target: constants, notes, the banner's regenerating command

A reader imports :mod:`.common` only; a new format (MJCF, SDF) is one more reader module.
"""
