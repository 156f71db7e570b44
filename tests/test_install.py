"""The installer refuses, with a clear message, systems it does not know (it is run for real
on fresh Debian 12 and 13 by CI and by ../shared/tools/fresh-machine-check)."""

from __future__ import annotations

import os
import subprocess

import pytest

from conftest import ROOT


def _run(etc):
    env = dict(os.environ, RODFEM_INSTALL_ETC=str(etc))
    return subprocess.run(["bash", str(ROOT / "scripts" / "install")], capture_output=True,
                          text=True, env=env, timeout=60)


def test_refuses_a_system_that_is_not_debian(tmp_path):
    p = _run(tmp_path)
    assert p.returncode != 0
    assert "not Debian" in p.stderr and "dolfinx 0.9.0" in p.stderr


def test_refuses_an_unknown_debian_release(tmp_path):
    (tmp_path / "debian_version").write_text("11.9\n")
    (tmp_path / "os-release").write_text("VERSION_CODENAME=bullseye\n")
    (tmp_path / "apt").mkdir()
    (tmp_path / "apt" / "sources.list").write_text(
        "deb http://deb.debian.org/debian bullseye main\n")
    p = _run(tmp_path)
    assert p.returncode != 0
    assert "Debian 'bullseye' is not supported" in p.stderr


def test_second_run_is_quick_and_changes_nothing():
    p = subprocess.run(["bash", str(ROOT / "scripts" / "install")], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    assert "apt packages present" in p.stdout and "install: ok" in p.stdout


def test_import_checks_the_dolfinx_release(monkeypatch):
    """``import rodfem`` / ``import crosssections`` refuse another dolfinx release in one line
    that says what is installed and how to get 0.9 (crosssections._stack)."""
    import importlib.metadata as md

    from crosssections import _stack
    from crosssections._stack import check_dolfinx, installed_version
    check_dolfinx("rodfem")  # the installed stack is 0.9
    assert installed_version() == md.version("fenics-dolfinx")  # what the metadata says
    monkeypatch.setattr(_stack, "installed_version", lambda: "0.10.0")
    with pytest.raises(ImportError, match=r"written for dolfinx 0\.9\.x; .* has dolfinx 0\.10\.0"):
        check_dolfinx("rodfem")


def test_one_version_for_both_packages():
    """pyproject.toml reads the version from crosssections._version (one source)."""
    import tomllib

    import crosssections
    import rodfem
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "version" in meta["project"]["dynamic"]
    assert meta["tool"]["setuptools"]["dynamic"]["version"]["attr"] == \
        "crosssections._version.__version__"
    assert rodfem.__version__ == crosssections.__version__
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
