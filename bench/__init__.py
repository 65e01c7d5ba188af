"""``make bench``: screwgen's benchmarks (``python -m bench``), written to BENCHMARKS.md.

Modules are named after what they measure: op_counts (operations after CSE vs CasADi's),
c_kernels (ns/call of the generated C vs CasADi's C code generator, and callgrind instruction
counts), numpy_batch (batched NumPy throughput), pinocchio_ref (single calls from Python),
regen (time to regenerate every kernel). ``report`` formats; ``inputs`` draws valid arguments.
Benchmarks are not timed tests: nothing here fails the build.
"""
