"""``python -m screwgen.codegen``: regenerate the chapter's kernels into generated/."""
import sys

from .cli import main

sys.exit(main(["generate", *sys.argv[1:]]))
