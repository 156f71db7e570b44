"""Sphinx helpers of the rodfem docs.

* :func:`write_gallery_sources`: the demos (``demos/*.py``, jupytext "light" scripts whose
  markdown cells are comment blocks) become sphinx-gallery scripts (a module docstring with the
  title, ``# %%`` text cells in reStructuredText) in a generated folder, so the demos stay the
  one source and the gallery cannot drift from them.
* :class:`FileScraper` and :func:`demo_argv`: each demo writes its pictures into a folder of its
  own (its command-line argument); the scraper puts every new PNG under the code block that
  wrote it.
* Citation links: every "source 000".."source 003" in the text of any page (user guide, theory,
  API docstrings, gallery), with its equation or section number, becomes a link to that source
  text's entry on the bibliography page.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from docutils import nodes

DOCS = Path(__file__).resolve().parents[1]
DEMO_OUT = DOCS / "_build" / "demo_out"

# -- demos -> sphinx-gallery ---------------------------------------------------------------------

_INLINE_CODE = re.compile(r"(?<![`\w])`([^`]+)`(?![`\w])")


def _md_to_rst(lines: list[str], first: bool) -> list[str]:
    """Markdown of a demo's comment cell to reStructuredText (the subset the demos use)."""
    out: list[str] = []
    in_literal = False
    for raw in lines:
        line = raw.rstrip()
        m = re.match(r"^(#{1,3}) (.*)$", line)
        if m and not in_literal:
            level, title = len(m.group(1)), _INLINE_CODE.sub(r"``\1``", m.group(2))
            char = "=" if (level == 1 or first) else "-"
            out += [title, char * len(title), ""]
            first = False
            continue
        if line.startswith("    ") and not in_literal and line.strip():
            # an indented block is a literal block: end the previous paragraph with "::"
            while out and not out[-1].strip():
                out.pop()
            if out and out[-1].endswith(":") and not out[-1].endswith("::"):
                out[-1] += ":"
            elif out:
                out += ["", "::"]
            else:
                out += ["::"]
            out.append("")
            in_literal = True
        elif in_literal and line.strip() and not line.startswith("    "):
            out.append("")
            in_literal = False
        out.append(line if in_literal else _INLINE_CODE.sub(r"``\1``", line))
    return out


def _cells(text: str):
    """Split a light-format script into ("md", lines) and ("code", lines) cells."""
    lines = text.splitlines()
    cells: list[tuple[str, list[str]]] = []
    code: list[str] = []
    i = 0

    def flush():
        while code and not code[-1].strip():
            code.pop()
        while code and not code[0].strip():
            code.pop(0)
        if code:
            cells.append(("code", list(code)))
        code.clear()

    while i < len(lines):
        line = lines[i]
        if line.strip() == "# +":
            flush()
            i += 1
            while i < len(lines) and lines[i].strip() != "# -":
                code.append(lines[i])
                i += 1
            flush()
            i += 1
            continue
        if line.startswith("#") and (i == 0 or not lines[i - 1].strip()):
            j = i
            while j < len(lines) and lines[j].startswith("#") and lines[j].strip() != "# +":
                j += 1
            if j == len(lines) or not lines[j].strip() or lines[j].strip() == "# +":
                flush()
                cells.append(("md", [ln[2:] if ln.startswith("# ") else ln[1:]
                                     for ln in lines[i:j]]))
                i = j
                continue
        code.append(line)
        i += 1
    flush()
    return cells


def convert_demo(text: str, stored_output: str | None = None) -> str:
    """A light-format demo as a sphinx-gallery script (same code, comments as rst cells)."""
    cells = _cells(text)
    out: list[str] = []
    first = True
    for idx, (kind, lines) in enumerate(cells):
        nxt = cells[idx + 1] if idx + 1 < len(cells) else None
        if kind == "md" and not first and nxt is not None and nxt[0] == "code" and \
                nxt[1][0][:1].isspace():
            # a comment cell inside an indented block (a `with` body): it stays a comment of
            # the code, indented like the code that follows (a gallery cell cannot split it)
            pad = nxt[1][0][: len(nxt[1][0]) - len(nxt[1][0].lstrip())]
            out[-1] = out[-1].rstrip("\n") + "\n\n" + "\n".join(
                (pad + "# " + ln).rstrip() for ln in lines) + "\n"
            cells[idx + 1] = ("cont", nxt[1])
            continue
        if kind == "cont":
            out[-1] = out[-1] + "\n".join(lines) + "\n"
            continue
        if kind == "md":
            rst = _md_to_rst(lines, first)
            if first:
                if stored_output is not None:
                    note = ("   This demo is not executed when the docs are built (a 3D solve "
                            "takes tens of seconds on the 2-core machine). The output below the "
                            "last code block is from a stored run; ``tests/test_solid_demos.py`` "
                            "runs the demo.")
                    rst += ["", ".. note::", "", note, ""]
                body = "\n".join(rst).replace('"""', r"\"\"\"")
                out.append('"""\n' + body.rstrip() + '\n"""\n')
                first = False
            else:
                out.append("# %%\n" + "\n".join(("# " + ln).rstrip() for ln in rst).rstrip()
                           + "\n")
        else:
            if first:  # a demo must open with its title cell
                raise ValueError("a demo must start with a '# # Title' comment cell")
            if out and not out[-1].startswith("# %%") and not out[-1].startswith('"""'):
                out.append("# %%\n")
            out.append("\n".join(lines) + "\n")
    if stored_output is not None:
        lit = ["Output of a stored run::", ""] + ["    " + ln for ln in
                                                    stored_output.rstrip().splitlines()]
        out.append("# %%\n" + "\n".join(("# " + ln).rstrip() for ln in lit) + "\n")
    return "\n".join(out)


GALLERY_HEADER = """\
Demos
=====

The literate demos of ``demos/`` (each is run by a test: ``tests/test_demos.py``,
``tests/test_rod_demos.py``, ``tests/test_solid_demos.py``). The section and rod demos are
executed when the docs are built, and their pictures and printed output are those of that run;
the two 3D-solid demos are shown with the output of a stored run (they take tens of seconds).
Run any of them yourself with ``.venv/bin/python demos/NAME.py`` (pictures need an X server: the
package starts Xvfb itself when ``DISPLAY`` is unset).
"""


def write_gallery_sources(demos: Path, dest: Path, *, stored_outputs: Path,
                          executed: tuple[str, ...]) -> None:
    """Regenerate ``dest`` from ``demos/*.py`` (files are rewritten only when they change)."""
    dest.mkdir(parents=True, exist_ok=True)
    wanted = {"README.txt": GALLERY_HEADER}
    for path in sorted(demos.glob("*.py")):
        stored = None
        if path.stem not in executed:
            f = stored_outputs / f"{path.stem}.txt"
            stored = f.read_text() if f.exists() else "(no stored output)"
        wanted[path.name] = convert_demo(path.read_text(), stored)
    for old in dest.iterdir():
        if old.name not in wanted:  # a demo's output folder from an executed gallery too
            if old.is_dir():
                shutil.rmtree(old)
            else:
                old.unlink()
    for name, text in wanted.items():
        f = dest / name
        if not f.exists() or f.read_text() != text:
            f.write_text(text)


def demo_argv(gallery_conf, script_vars):
    """Command-line arguments of a demo run by sphinx-gallery: a fresh folder for its files."""
    stem = Path(script_vars["src_file"]).stem
    out = DEMO_OUT / stem
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    return ["--out", str(out)] if stem.startswith("rod_") else [str(out)]


class FileScraper:
    """Scraper for pictures that a demo writes as files (into its :func:`demo_argv` folder)."""

    def __init__(self):
        self.seen: set[Path] = set()

    def __repr__(self):  # stable, so that Sphinx's environment is not invalidated every build
        return "FileScraper()"

    def __call__(self, block, block_vars, gallery_conf):
        from sphinx_gallery.scrapers import figure_rst

        folder = DEMO_OUT / Path(block_vars["src_file"]).stem
        new = sorted((p for p in folder.rglob("*.png") if p not in self.seen),
                     key=lambda p: (p.stat().st_mtime, p.name))
        names = []
        for p, target in zip(new, block_vars["image_path_iterator"]):
            shutil.copyfile(p, target)
            self.seen.add(p)
            names.append(target)
        return figure_rst(names, gallery_conf["src_dir"])


# -- "source 00N (eq)" -> bibliography links -----------------------------------------------------

SOURCE_RE = re.compile(
    r"\b[Ss]ources? (00[0-3])((?:,? (?:eqs?\. |ch\. |sec\. |exercise )?"
    r"(?:\(\d+[a-z.]?\d*[a-z]?\)(?:-\(\d+[a-z.]?\d*[a-z]?\))?|\d+\.\d+(?:\.\d+)?|\d+))*)")
_SKIP = (nodes.literal, nodes.literal_block, nodes.reference, nodes.title, nodes.math,
         nodes.math_block, nodes.raw, nodes.FixedTextElement)


def _link_sources(app, doctree, docname):
    if app.builder.format != "html":
        return
    target = app.builder.get_relative_uri(docname, "bibliography")
    for text in list(doctree.findall(nodes.Text)):
        parent = text.parent
        if parent is None or isinstance(parent, _SKIP) or any(
                isinstance(a, _SKIP) for a in _ancestors(parent)):
            continue
        s = str(text)
        if not SOURCE_RE.search(s):
            continue
        pieces, pos = [], 0
        for m in SOURCE_RE.finditer(s):
            if m.start() > pos:
                pieces.append(nodes.Text(s[pos:m.start()]))
            ref = nodes.reference("", "", internal=True,
                                  refuri=f"{target}#source-{m.group(1)}",
                                  reftitle=f"source {m.group(1)} in the bibliography")
            ref += nodes.Text(m.group(0))
            pieces.append(ref)
            pos = m.end()
        if pos < len(s):
            pieces.append(nodes.Text(s[pos:]))
        parent.replace(text, pieces)


def _ancestors(node):
    while node.parent is not None:
        node = node.parent
        yield node



# -- docstrings: plain-text conventions of the library made valid reStructuredText ------------
# The library's docstrings are written to be read as text (``|x|`` for a norm, markdown tables,
# indented formulas). These fixes run before napoleon, change nothing in the library, and keep
# the build free of warnings:
#   * ``|`` is escaped (a norm is not a substitution reference);
#   * a markdown table becomes a ``list-table``;
#   * an indented formula after a blank line becomes a literal block;
#   * a formula's continuation line is joined to its line;
#   * a lone ``*`` (``*_at``) is escaped;
#   * a napoleon section opened on the docstring's first line gets its body indented.

_SECTION = re.compile(r"^\s*(Args|Arguments|Attributes|Returns|Raises|Yields|Examples?|Notes?|"
                      r"Warnings?|References|See Also|Methods|Keyword Args):\s*$")


def _indent(s: str) -> int:
    return len(s) - len(s.lstrip())


def _md_table(block: list[str]) -> list[str]:
    rows = []
    for ln in block:
        s = ln.strip()
        if re.match(r"^\|[\s:|-]+\|$", s):
            continue
        cells = [c.strip() for c in re.split(r"\s\|\s", " " + s[1:-1] + " ")]
        rows.append([c.replace("|", r"\|") or r"\ " for c in cells])
    ncol = max(len(r) for r in rows)
    out = ["", ".. list-table::", "   :header-rows: 1", ""]
    for r in rows:
        r = r + [r"\ "] * (ncol - len(r))
        out.append("   * - " + r[0])
        out += ["     - " + c for c in r[1:]]
    out.append("")
    return out


def _fix_docstring(lines: list[str]) -> list[str]:
    if not lines:
        return lines
    # a section header on the first line with an unindented body
    if _SECTION.match(lines[0]) and len(lines) > 1 and lines[1].strip() and not _indent(lines[1]):
        lines = [lines[0]] + ["    " + ln if ln.strip() else ln for ln in lines[1:]]
    out: list[str] = []
    i, n = 0, len(lines)
    section_indent = None
    literal_indent = None
    while i < n:
        ln = lines[i]
        s = ln.strip()
        ind = _indent(ln)
        # markdown table
        if s.startswith("|") and s.endswith("|") and i + 1 < n and re.match(
                r"^\|[\s:|-]+\|$", lines[i + 1].strip()):
            j = i
            while j < n and lines[j].strip().startswith("|"):
                j += 1
            out += [" " * ind + x if x else x for x in _md_table(lines[i:j])]
            i = j
            continue
        if literal_indent is not None:
            if s and ind <= literal_indent:
                literal_indent = None
            else:
                out.append(ln)
                i += 1
                continue
        if section_indent is not None and s and ind <= section_indent and not _SECTION.match(ln):
            section_indent = None
        if _SECTION.match(ln):
            section_indent = ind
        prev = next((x for x in reversed(out) if x.strip()), None)
        prev_blank = bool(out) and not out[-1].strip()
        if s and prev is not None and section_indent is None:
            pind = _indent(prev)
            if ind > pind and not prev_blank and not prev.rstrip().endswith(":"):
                out[-1] = out[-1].rstrip() + " " + _escape(s)  # a continuation line
                i += 1
                continue
            if ind >= pind + 4 and prev_blank:
                # an indented block after a paragraph: a literal block (formulas)
                k = len(out) - 1
                while k >= 0 and not out[k].strip():
                    k -= 1
                if out[k].rstrip().endswith("::"):
                    pass
                elif out[k].rstrip().endswith(":"):
                    out[k] = out[k].rstrip() + ":"
                else:
                    out.insert(len(out) - 1, " " * pind + "::")
                    out.insert(len(out) - 1, "")
                literal_indent = pind
                out.append(ln)
                i += 1
                continue
        if s.endswith("::"):
            literal_indent = ind
            out.append(ln)
            i += 1
            continue
        out.append(_escape(ln))
        i += 1
    return out


def _escape(ln: str) -> str:
    """Escape norms ``|x|`` and a lone ``*`` outside inline literals (a leading bullet stays)."""
    m = re.match(r"^(\s*[*-] )", ln)
    head, ln = (m.group(1), ln[m.end():]) if m else ("", ln)
    parts = re.split(r"(``[^`]*``)", ln)
    for k in range(0, len(parts), 2):
        p = parts[k].replace("|", r"\|")
        if len(re.findall(r"(?<!\*)\*(?!\*)", p)) % 2:
            p = re.sub(r"(?<![*\\])\*(?!\*)", r"\\*", p)
        parts[k] = p
    return head + "".join(parts)


def _process_docstring(app, what, name, obj, options, lines):
    lines[:] = _fix_docstring(list(lines))


def setup(app):
    app.connect("doctree-resolved", _link_sources)
    app.connect("autodoc-process-docstring", _process_docstring, priority=100)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
