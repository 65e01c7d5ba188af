"""What a kernel and a generation are: the registry (``Kernel``, ``KernelSpec``, ``@kernel``,
``declare``), the argument types, and a generation's ``Target`` with the banner of its files.

The lowest layer of ``codegen``: it imports nothing of it, only :mod:`screwgen.derivations`.
"""
