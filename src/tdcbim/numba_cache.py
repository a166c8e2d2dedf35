"""The kernel loaded with a numba cache wherever tdcbim runs.

The kernel's functions are compiled with cache=True, and numba refuses to even define
them (at import) where it finds no writable cache folder: not beside the source, not in
the user's cache folder (NUMBA_CACHE_DIR unset). `load_kernel` then falls back to a
temporary folder, reused by later runs, with a one-line warning on stderr. The command
modules that import the model (cli/experiments.py, cli/data.py) call it before anything
imports the model. The Snakefile imports no model (experiments/plan.py).
"""

from __future__ import annotations

import os
import sys
import tempfile

import numba


def load_kernel() -> None:
    """Import the kernel with a cache; where no cache folder is writable (numba finds
    none), into a temporary one, with a one-line warning."""
    try:
        # inside the function and its try: the kernel's import is what raises "cannot cache"
        import tdcbim.model.kernel  # noqa: F401
    except RuntimeError as exc:
        if "cannot cache" not in str(exc):
            raise
        folder = os.path.join(tempfile.gettempdir(), f"tdcbim-numba-{os.getuid()}")  # reused by later runs
        os.makedirs(folder, exist_ok=True)
        numba.config.CACHE_DIR = folder
        print(f"tdcbim: warning: no writable numba cache folder; compiling into {folder}", file=sys.stderr)
        # again, into the cache folder just set
        import tdcbim.model.kernel  # noqa: F401, F811
