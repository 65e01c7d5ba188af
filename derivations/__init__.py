"""The chapter's mathematics in SymPy, one module per section; pure SymPy, no I/O.

Every function takes SymPy matrices and returns SymPy matrices. On generic symbols it gives the
expressions that become kernels (:mod:`screwgen.codegen.chapter.kernels`); on a parameterised instance it
gives the objects the claims are proven on (:mod:`screwgen.derivations.claims`).
Conventions are written down once, in :mod:`screwgen.derivations.conventions`. A function that is
a kernel carries its kernel's signature as annotations (:mod:`screwgen.derivations.types`) and its
summary as the first line of its docstring; ``codegen`` registers it as it is, and nothing here
imports ``codegen``.
"""
