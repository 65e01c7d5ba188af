"""For whoever checks kernels: valid inputs drawn by each argument's type (:mod:`.samples`) and
ctypes bindings of a compiled C kernel (:mod:`.cbridge`). The tests and the benchmarks use them,
and so can a user testing a kernel of their own; nothing of the generator imports them.
"""
