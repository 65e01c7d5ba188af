"""The output folder: render the lowered kernels through every backend, write them as a target's
files (all or nothing, :mod:`screwgen.codegen.files`), build what a backend builds, and copy the
C sources out (:mod:`.generate`, :mod:`.build`, :mod:`.csources`).

Above the two sources of kernels: :func:`.generate.generate` applies the chapter's rules (its
names stay apart from every other target's) and generates the chapter's kernels by default.
"""
