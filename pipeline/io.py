"""Writing results: compressed NetCDF and figures, atomic, readable, and safe against interrupts.

Every output is written to a temporary file beside its target, then renamed onto it, so a failure
leaves nothing at the target. The temporary name carries the writer's process id, so that a
temporary file left by a killed writer (SIGKILL) is recognised and removed by the next writer of
the same target. SIGINT and SIGTERM arriving during a write are held until the file is complete
(an interrupt inside the netCDF library's close can hang it), then acted on. A written file gets
the permissions ``open()`` would give it under the user's umask (``mkstemp`` gives 0600).
"""

import contextlib
import os
import re
import signal
import threading
from pathlib import Path

import numpy as np

ENCODING = {"zlib": True, "complevel": 4, "shuffle": True}
"""Lossless compression of every numeric NetCDF variable."""

_INTERRUPTS = (signal.SIGINT, signal.SIGTERM)


def _temporary_path(target):
    return target.with_name(f".{target.name}.{os.getpid()}.tmp{target.suffix}")


def _remove_orphans(target):
    """Delete temporary files of ``target`` whose writing process no longer exists."""
    pattern = re.compile(rf"^\.{re.escape(target.name)}\.(\d+)\.tmp{re.escape(target.suffix)}$")
    for candidate in target.parent.glob(f".{target.name}.*.tmp*"):
        match = pattern.match(candidate.name)
        if match is None:
            continue
        pid = int(match.group(1))
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            candidate.unlink(missing_ok=True)
        except PermissionError:
            pass  # alive, owned by someone else


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def _interrupts_held():
    """Hold SIGINT/SIGTERM for the duration of the block, then deliver the first one received."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received = []
    previous = {s: signal.signal(s, lambda signum, frame: received.append(signum)) for s in _INTERRUPTS}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        if received:
            signal.raise_signal(received[0])


@contextlib.contextmanager
def atomic_target(target):
    """Yield the temporary path to write ``target`` at; rename it onto ``target`` when the block
    completes (interrupts held for the rename alone, so that a long writer such as a spooled run
    stays interruptible). On any failure, or an interrupt, the temporary file is removed and
    ``target`` is untouched."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    _remove_orphans(target)
    tmp = _temporary_path(target)
    try:
        yield tmp
        with _interrupts_held():
            os.chmod(tmp, 0o666 & ~_umask())
            os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


def atomic_write(target, write):
    """Call ``write(temporary_path)``, then rename the temporary file onto ``target``
    (:func:`atomic_target`), with interrupts held until the file is in place."""
    with _interrupts_held(), atomic_target(target) as tmp:
        write(tmp)


def write_netcdf(ds, path):
    """Write ``ds`` compressed (netcdf4 engine, :data:`ENCODING`) to ``path`` atomically."""
    encoding = {
        name: dict(ENCODING)
        for name, var in {**ds.data_vars, **ds.coords}.items()
        if np.issubdtype(var.dtype, np.number)
    }
    atomic_write(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding))


def save_figure(fig, path, data=None):
    """Save a figure as PNG (and PDF beside it) atomically; save the data behind it as NetCDF.

    ``data`` is an ``xr.Dataset`` written to ``path`` with the suffix ``.nc`` in place of ``.png``.
    """
    path = Path(path)
    for target in (path, path.with_suffix(".pdf")):
        atomic_write(
            target, lambda tmp, fmt=target.suffix[1:]: fig.savefig(tmp, dpi=200, bbox_inches="tight", format=fmt)
        )
    if data is not None:
        write_netcdf(data, path.with_suffix(".nc"))


def write_text(path, text):
    """Write a text file (report, manifest) atomically."""
    atomic_write(path, lambda tmp: Path(tmp).write_text(text))
