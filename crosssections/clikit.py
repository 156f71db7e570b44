"""What both command lines share: exit codes, one-line errors printed once, output files that
are checked before the work and written atomically.

Exit codes (both tools):

====  =====================================================================================
0     done (converged)
1     the solve did not converge (OUT holds the last converged state, ``converged: false``)
2     bad input (one line naming the key, what is wrong and the fix)
3     internal error (one line asking for a report; the traceback with ``-v``)
====  =====================================================================================
"""

from __future__ import annotations

import json
import logging
import os
import pathlib
import sys
import tempfile
import time
from typing import Any

__all__ = ["EXIT_OK", "EXIT_NOT_CONVERGED", "EXIT_INPUT", "EXIT_INTERNAL", "one_line",
           "check_output_path", "write_json_atomic", "print_error", "json_default",
           "form_cache_is_cold", "json_text", "to_stderr", "StderrLines"]

EXIT_OK, EXIT_NOT_CONVERGED, EXIT_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


def one_line(text: str) -> str:
    """A message on one line (whitespace runs collapsed)."""
    return " ".join(str(text).split())


def _unread(fd: int) -> int:
    """Bytes written to the pipe ``fd`` that its reader has not read yet (0 if not a pipe)."""
    import fcntl
    import stat
    import struct
    import termios

    try:
        if not stat.S_ISFIFO(os.fstat(fd).st_mode):
            return 0
        return int(struct.unpack("i", fcntl.ioctl(fd, termios.FIONREAD, b"\0\0\0\0"))[0])
    except (OSError, ValueError):
        return 0


#: under mpirun, the pause before a line on stderr that lets mpirun read stdout first (a pty,
#: whose unread bytes cannot be counted from this side)
MPIRUN_STDOUT_PAUSE = 0.02


def to_stderr(*parts: object) -> None:
    """``print(*parts, file=sys.stderr)`` as one whole line on stderr, also under mpirun.

    Open MPI 5's mpirun (5.0.7 here) forwards a rank's stdout and stderr through PMIx, which
    keeps the unterminated end of a read ("residual") and prepends it to that process's next
    output *on either stream* (openpmix/openpmix#3858). So a table's last, partly read line on
    stdout came out in front of our one-line error on stderr, and ``print``'s two writes (the
    text, then the newline: Python's stderr writes through) left the error's text on stdout and
    its newline on stderr; CI lost an error line that way. The care: one write; under mpirun
    (``PMIX_RANK`` set) a pause of :data:`MPIRUN_STDOUT_PAUSE` for mpirun to read stdout (a pty)
    before it, and the wait until mpirun has read stderr (a pipe, counted) after it.
    """
    under_mpirun = "PMIX_RANK" in os.environ
    sys.stdout.flush()
    if under_mpirun:
        time.sleep(MPIRUN_STDOUT_PAUSE)
    sys.stderr.write(" ".join(map(str, parts)) + "\n")
    sys.stderr.flush()
    if under_mpirun:
        start = time.monotonic()
        while _unread(sys.stderr.fileno()) and time.monotonic() - start < 0.5:
            time.sleep(0.001)


class StderrLines(logging.Handler):
    """A logging handler writing each record with :func:`to_stderr` (whole lines under
    mpirun)."""

    def emit(self, record: logging.LogRecord) -> None:
        try:
            to_stderr(self.format(record))
        except Exception:  # logging's own contract: a handler never raises
            self.handleError(record)


def print_error(tool: str, message: str, *, rank: int = 0, kind: str = "error") -> None:
    """``TOOL: error: MESSAGE`` on stderr, once (rank 0 only)."""
    if rank == 0:
        to_stderr(f"{tool}: {kind}: {one_line(message)}")


class OutputPathError(ValueError):
    """An output path cannot be written (checked before any work)."""


def check_output_path(path: str | os.PathLike, what: str = "output", *,
                      directory: bool = False) -> pathlib.Path:
    """Check that ``path`` can be written (its folder can be made, it is not a folder itself,
    and nothing in its way is a plain file) before the work starts; returns it.

    Raises :class:`OutputPathError` naming the path and the problem.
    """
    p = pathlib.Path(path)
    if p.exists():
        if directory and not p.is_dir():
            raise OutputPathError(f"{what} {str(p)!r} is a file, not a folder")
        if not directory and p.is_dir():
            raise OutputPathError(f"{what} {str(p)!r} is a folder; give a file name")
    parent = p if directory else p.parent
    probe = parent
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise OutputPathError(f"{what} {str(p)!r}: {str(probe)!r} is a file, so the folder "
                              f"{str(parent)!r} cannot be made; choose another path")
    if not os.access(probe, os.W_OK):
        raise OutputPathError(f"{what} {str(p)!r}: the folder {str(probe)!r} is not writable")
    return p


def json_default(o: Any) -> Any:
    if hasattr(o, "tolist"):
        return o.tolist()
    if isinstance(o, pathlib.Path):
        return str(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def json_text(data: Any, *, indent: int = 1) -> str:
    """JSON text of ``data`` with non-finite numbers as null (what :func:`write_json_atomic`
    writes; for ``--json -``)."""
    return json.dumps(_finite(data), indent=indent, default=json_default)


def write_json_atomic(path: str | os.PathLike, data: Any, *, indent: int = 1) -> pathlib.Path:
    """Write JSON through a temporary file in the same folder and a rename, so that a reader
    (or a full disk) never sees a half-written file. Non-finite numbers are written as null
    (JSON has no NaN)."""
    p = pathlib.Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(_finite(data), indent=indent, default=json_default)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return p


def _finite(x: Any) -> Any:
    import math
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_finite(v) for v in x]
    if hasattr(x, "tolist"):
        return _finite(x.tolist())
    return x


#: the command line's notice of a first run's compilation (set by the CLI when the cache is
#: cold), printed by :func:`compiling` when the first forms are about to be compiled, so that
#: an input refused before any compilation stays one line
_compile_notice: str | None = None


def announce_compilation(message: str | None) -> None:
    """Arm (or with None disarm) the notice that :func:`compiling` prints once."""
    global _compile_notice
    _compile_notice = message


def compiling() -> None:
    """Called where a run is about to compile its forms (after its input is checked): prints
    the armed first-run notice to standard error, once."""
    global _compile_notice
    if _compile_notice:
        to_stderr(_compile_notice)
        _compile_notice = None


def first_run_notice_wanted() -> bool:
    """The form cache is cold (:func:`form_cache_is_cold`) and ``RODFEM_FIRST_RUN_NOTICE`` is
    not ``0`` (the test suite sets it so that what a tool prints does not depend on the state
    of the machine's cache)."""
    return os.environ.get("RODFEM_FIRST_RUN_NOTICE", "1") != "0" and form_cache_is_cold()


def form_cache_is_cold() -> bool:
    """True when the FEniCSx form cache holds (almost) nothing: the first run compiles every
    form (tens of seconds), later runs load them in milliseconds."""
    root = pathlib.Path(os.environ.get("XDG_CACHE_HOME", pathlib.Path.home() / ".cache"))
    cache = root / "fenics"
    found = 0
    try:  # stop at the fifth: globbing a warm cache of thousands of files took 33 ms a run
        with os.scandir(cache) as entries:
            for e in entries:
                if e.name.endswith(".so"):
                    found += 1
                    if found >= 5:
                        return False
    except OSError:
        return True
    return True
