"""The docs cannot rot: they build with warnings as errors, and their examples run.

Conventions (docs/README_docs.md, "Code blocks are tested"):

- every ```python block of README.md and docs/**/*.md is executed: the blocks of one file in
  one fresh process, in order, in a scratch folder;
- every ```sh / ```bash / ```console / ```shell block whose lines are all ``python -m
  crosssections ...`` or ``python -m rodfem ...`` commands (also ``.venv/bin/python -m ...``)
  is run line by line from the repository root and must exit 0; identical commands run once;
- a block preceded by ``<!-- no-test -->`` is not run; ``<!-- expect-exit: N -->`` expects
  status N from each command of the block;
- an unmarked shell block with any other command fails here, so every example is either
  runnable or explicitly marked.

Expected values: the exit statuses documented in docs/guide/cli.md (0 done, 2 bad input), and
that each Python block runs to its end (blocks that compute print what they check).
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

pytestmark = pytest.mark.docs

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
SHELL = {"sh", "bash", "console", "shell"}
RUNNABLE = re.compile(r"^(?:\.venv/bin/)?(?:python3?\s+-m\s+)?(crosssections|rodfem)(\s|$)")


@dataclass
class Block:
    path: Path
    line: int
    lang: str
    text: str
    marker: str | None  # "no-test" or "expect-exit: N"


def doc_files() -> list[Path]:
    skip = {"_build", "_gallery_src", "gallery"}
    files = [ROOT / "README.md"]
    files += sorted(p for p in DOCS.rglob("*.md")
                    if not skip & set(p.relative_to(DOCS).parts))
    return files


def blocks(path: Path) -> list[Block]:
    """Fenced code blocks of a markdown file, with the HTML-comment marker just before each."""
    lines = path.read_text().splitlines()
    out, i = [], 0
    while i < len(lines):
        m = re.match(r"^(\s*)(`{3,}|~{3,})\s*([\w+-]*)", lines[i])
        if not m or lines[i].strip().startswith("```{"):
            if m and lines[i].strip().startswith("```{"):  # a MyST directive: skip its body
                fence = m.group(2)
                i += 1
                while i < len(lines) and not lines[i].strip().startswith(fence):
                    i += 1
            i += 1
            continue
        fence, lang = m.group(2), m.group(3).lower()
        j = i + 1
        while j < len(lines) and not lines[j].strip().startswith(fence):
            j += 1
        k = i - 1
        while k >= 0 and not lines[k].strip():
            k -= 1
        mk = re.match(r"^\s*<!--\s*(no-test|expect-exit:\s*\d+)\s*-->\s*$", lines[k]) if k >= 0 \
            else None
        out.append(Block(path, i + 1, lang, "\n".join(lines[i + 1:j]),
                         mk.group(1) if mk else None))
        i = j + 1
    return out


ALL = [b for f in doc_files() for b in blocks(f)]


def _where(b: Block) -> str:
    return f"{b.path.relative_to(ROOT)}:{b.line}"


def _env() -> dict:
    return dict(os.environ, PYTHONPATH=str(ROOT))


# -- shell blocks ---------------------------------------------------------------------------

def shell_commands() -> list[tuple[str, int, str]]:
    """(command, expected status, where) for every runnable shell line, each command once."""
    seen, cmds, bad = set(), [], []
    for b in ALL:
        if b.lang not in SHELL or b.marker == "no-test":
            continue
        status = int(b.marker.split(":")[1]) if b.marker else 0
        for ln in b.text.splitlines():
            cmd = re.sub(r"\s+#.*$", "", ln.strip().removeprefix("$ ")).strip()
            if not cmd:
                continue
            if not RUNNABLE.match(cmd) or any(c in cmd for c in "<>|;&`$") or "..." in cmd:
                bad.append(f"{_where(b)}: {cmd!r}")
                continue
            if (cmd, status) not in seen:
                seen.add((cmd, status))
                cmds.append((cmd, status, _where(b)))
    if bad:
        cmds.append(("", -1, "\n".join(bad)))
    return cmds


def _argv(cmd: str) -> list[str]:
    words = shlex.split(cmd)
    if words[0].endswith("python") or words[0].endswith("python3"):
        words = words[1:]
    if words[0] == "-m":
        words = words[1:]
    return [sys.executable, "-m", *words]


@pytest.mark.parametrize("cmd,status,where", shell_commands(),
                         ids=[c[0][:60] or "unmarked" for c in shell_commands()])
def test_shell_block(cmd, status, where):
    if status == -1:
        pytest.fail("shell blocks that cannot run must be marked <!-- no-test -->:\n" + where)
    p = subprocess.run(_argv(cmd), cwd=ROOT, env=_env(), capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == status, (f"{where}: `{cmd}` exited {p.returncode}, expected "
                                    f"{status}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    if status == 2:  # bad input: one line on stderr naming the problem
        assert len(p.stderr.strip().splitlines()) == 1 and "error" in p.stderr, p.stderr


# -- python blocks --------------------------------------------------------------------------

def python_pages() -> list[Path]:
    return sorted({b.path for b in ALL if b.lang == "python" and b.marker != "no-test"})


@pytest.mark.parametrize("path", python_pages(),
                         ids=[str(p.relative_to(ROOT)) for p in python_pages()])
def test_python_blocks(path, tmp_path):
    parts = []
    for b in blocks(path):
        if b.lang != "python" or b.marker == "no-test":
            continue
        parts.append(f"print('--- block {_where(b)}', flush=True)\n{b.text}\n")
    script = tmp_path / "blocks.py"
    script.write_text("\n".join(parts))
    p = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=_env(),
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, (f"{path.relative_to(ROOT)}: a python block failed\n"
                               f"{p.stdout[-3000:]}\n{p.stderr[-3000:]}")


# -- the conventions themselves -------------------------------------------------------------

def test_blocks_found():
    """The parser sees the README's examples (a guard against a parser that finds nothing)."""
    readme = [b for b in ALL if b.path.name == "README.md"]
    runnable = [b for b in readme if b.lang in SHELL and b.marker != "no-test"]
    assert len(runnable) >= 3, [(_where(b), b.lang, b.marker) for b in readme]
    assert any(b.lang == "python" for b in ALL)


def test_readme_short_with_setup_and_test_commands():
    """Issue 11: the README is at most 10,000 characters and keeps CI's two commands."""
    text = (ROOT / "README.md").read_text()
    assert len(text) <= 10_000, len(text)
    assert "scripts/install" in text and ".venv/bin/python -m pytest" in text


def test_readme_pictures_exist():
    text = (ROOT / "README.md").read_text()
    pics = re.findall(r"\]\((docs/_static/[^)]+\.png)\)", text)
    assert len(pics) >= 3
    for p in pics:
        assert (ROOT / p).stat().st_size > 1000, p


# -- the build ------------------------------------------------------------------------------

@pytest.mark.slow
def test_docs_build(tmp_path):
    """The whole site builds with warnings as errors (gallery executed: a few minutes)."""
    for f in (DOCS / "gallery").glob("*.md5"):  # execute the demos even if unchanged
        f.unlink()
    p = subprocess.run([sys.executable, "-m", "sphinx", "-W", "-b", "html", "-q",
                        "-d", str(tmp_path / "doctrees"), str(DOCS), str(tmp_path / "html")],
                       cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=1800)
    assert p.returncode == 0, p.stderr[-5000:]
    assert (tmp_path / "html" / "index.html").exists()
    assert (tmp_path / "html" / "gallery" / "rod_bend.html").exists()


def test_docs_build_without_gallery(tmp_path):
    """The site builds with warnings as errors, demos not executed (the default suite's check)."""
    env = dict(_env(), RODFEM_DOCS_GALLERY="0")
    p = subprocess.run([sys.executable, "-m", "sphinx", "-W", "-b", "html", "-q",
                        "-d", str(tmp_path / "doctrees"), str(DOCS), str(tmp_path / "html")],
                       cwd=ROOT, env=env, capture_output=True, text=True, timeout=1800)
    assert p.returncode == 0, p.stderr[-5000:]
    for page in ("bibliography", "reference/scene", "theory/sections", "api/crosssections"):
        assert (tmp_path / "html" / f"{page}.html").exists(), page
    # "source 001 (6.28)" in the text links to the bibliography
    html = (tmp_path / "html" / "theory" / "sections.html").read_text()
    assert 'bibliography.html#source-003' in html


def test_gallery_sources_replace_an_executed_gallery(tmp_path):
    """An executed gallery (``-m slow``) leaves the demos' output folder in the gallery sources;
    regenerating them removed files only and failed on that folder (IsADirectoryError: the
    default suite's docs build then failed on a machine that had run the slow checks)."""
    sys.path.insert(0, str(DOCS / "_ext"))
    import rodfem_docs

    demos = tmp_path / "demos"
    demos.mkdir()
    (demos / "a.py").write_text("# # A demo\n#\n# What it shows.\n\nx = 1\n")
    dest = tmp_path / "src"
    (dest / "demo_out").mkdir(parents=True)
    (dest / "demo_out" / "f.png").write_bytes(b"png")
    (dest / "stale.py").write_text("")
    rodfem_docs.write_gallery_sources(demos, dest, stored_outputs=tmp_path, executed=())
    assert sorted(p.name for p in dest.iterdir()) == ["README.txt", "a.py"]
