"""Check, on import, that the installed dolfinx is the release this code is written for.

Reads the installed distribution's version (``fenics-dolfinx``) from its metadata directory's
name, so importing the package does not import dolfinx itself (0.1 s); an absent or different
dolfinx is an ImportError with one clear line saying what is installed and how to get the
right one.
"""

from __future__ import annotations

from crosssections._version import DOLFINX_SERIES

__all__ = ["check_dolfinx"]

_FIX = ("run scripts/install (Debian 12 or 13: FEniCSx 0.9 from Debian 13's packages), or "
        "install dolfinx 0.9.x and use a venv made with --system-site-packages")


def installed_version() -> str | None:
    """The version of the installed fenics-dolfinx, or None: the name of its ``.dist-info``
    (or ``.egg-info``) directory beside the package (what ``importlib.metadata.version`` reads,
    found in 0.2 ms instead of its 120 ms scan of every distribution on the path), then
    ``importlib.metadata`` for any other layout."""
    import importlib.util
    from pathlib import Path

    spec = importlib.util.find_spec("dolfinx")
    if spec is None:
        return None
    for where in spec.submodule_search_locations or ():
        for info in sorted(Path(where).parent.glob("fenics_dolfinx-*.*-info")):
            v = info.name[len("fenics_dolfinx-"):].rsplit(".", 1)[0]
            if v[:1].isdigit():
                return v
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("fenics-dolfinx")
    except PackageNotFoundError:
        return None


def check_dolfinx(package: str) -> None:
    found = installed_version()
    if found is None:
        try:  # a source build without metadata: ask the module itself
            import dolfinx
            found = dolfinx.__version__
        except ImportError:
            raise ImportError(f"{package} needs dolfinx {DOLFINX_SERIES[0]}.{DOLFINX_SERIES[1]} "
                              f"(FEniCSx), which this Python ({_python()}) does not have: "
                              f"{_FIX}") from None
    parts = tuple(int(p) for p in found.split(".")[:2] if p.isdigit())
    if parts != DOLFINX_SERIES:
        raise ImportError(f"{package} is written for dolfinx {DOLFINX_SERIES[0]}."
                          f"{DOLFINX_SERIES[1]}.x; this Python ({_python()}) has dolfinx "
                          f"{found}: {_FIX}")


def _python() -> str:
    import sys
    return sys.executable
