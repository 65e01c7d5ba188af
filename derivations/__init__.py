"""The chapter's mathematics in SymPy, one module per section; pure SymPy, no I/O.

Every function takes SymPy matrices and returns SymPy matrices. On generic symbols it gives the
expressions that become kernels (:mod:`screwgen.codegen.kernels`); on a parameterised instance it
gives the objects the claims are proven on (:mod:`screwgen.derivations.claims`).
Conventions are written down once, in :mod:`screwgen.derivations.conventions`.
"""
