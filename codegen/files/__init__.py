"""The files of an output folder: writes that are all-or-nothing under the folder's lock
(:mod:`.fsio`), and the manifest of what screwgen wrote there, so that it never overwrites or
deletes a file it did not write (:mod:`.manifest`).

Below the backends, whose build steps write through it; it imports nothing else of ``codegen``.
"""
