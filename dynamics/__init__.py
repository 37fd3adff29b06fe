"""Vehicle/track coupled dynamics with rigid and elastic wheelsets.

Compiled kernels. The numba kernels of the package are cached in its ``__pycache__`` folders
(``cache=True``). Numba keys a cached kernel on its own source file only, so a kernel compiled
with the kernels of other modules inside it (the compiled time loop of :mod:`dynamics.stepping`,
the coupled acceleration of :mod:`dynamics.system`) would outlive an edit of those. On import the
package compares a digest of all its sources with the one its cache was built from and drops the
cache where they differ (:func:`_refresh_kernel_cache`): after an edit the kernels compile anew.
"""

import hashlib
import os
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def _refresh_kernel_cache(package=_PACKAGE):
    """Remove the package's cached kernels (``__pycache__/*.nbi``, ``*.nbc``) unless they were
    built from the sources as they are (the digest in ``__pycache__/kernel_sources.sha256``), and
    record the digest of these; a read-only installation keeps its cache."""
    digest = hashlib.sha256()
    for source in sorted(package.rglob("*.py")):
        digest.update(source.relative_to(package).as_posix().encode() + b"\0" + source.read_bytes())
    stamp = package / "__pycache__" / "kernel_sources.sha256"
    try:
        if stamp.is_file() and stamp.read_text() == digest.hexdigest():
            return
        for cached in (*package.rglob("__pycache__/*.nbi"), *package.rglob("__pycache__/*.nbc")):
            cached.unlink(missing_ok=True)
        stamp.parent.mkdir(exist_ok=True)
        partial = stamp.with_name(f"{stamp.name}.{os.getpid()}")
        partial.write_text(digest.hexdigest())
        partial.replace(stamp)
    except OSError:
        pass


_refresh_kernel_cache()
