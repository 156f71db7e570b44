"""``--docs``: a benchmark also writes what it prints as the docs page docs/benchmarks/<name>.md.

Used by every benchmark script as

    if __name__ == "__main__":
        with docs_page("rods", __doc__):
            main()

and each script's argparse accepts ``--docs``. The printed output is unchanged: stdout is
copied (not redirected) while the benchmark runs, and when it ends without an error the page is
written: a title, the date and machine, the command, the script's docstring (its references)
and the output, where markdown tables, ``### `` headings and picture lines
(``![title](file.png)``, the time-against-error figures of ``_plots.py``) stay markdown and any
other lines are kept verbatim in text blocks.
"""

from __future__ import annotations

import contextlib
import datetime
import io
import os
import pathlib
import platform
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAGES = ROOT / "docs" / "benchmarks"

TITLES = {
    "sections": "Sections: time against error (`benchmarks/sections.py`)",
    "rods": "Rods: time against error (`benchmarks/rods.py`)",
    "composite_sections": "Composite sections (`benchmarks/composite_sections.py`)",
    "solid": "The 3D solid (`benchmarks/solid.py`)",
    "rod_vs_3d": "The rod against the 3D solid (`benchmarks/rod_vs_3d.py`)",
    "rotating": "Rotating frames and Campbell diagrams (`benchmarks/rotating.py`)",
    "throughput": "Many sections in one process (`benchmarks/throughput.py`)",
    "dynamics": "Rods in motion: time against error (`benchmarks/dynamics.py`)",
}


class _Tee(io.TextIOBase):
    def __init__(self, stream):
        self.stream, self.buffer_ = stream, io.StringIO()

    def write(self, s):
        self.buffer_.write(s)
        return self.stream.write(s)

    def flush(self):
        self.stream.flush()


def as_markdown(output: str) -> str:
    """Printed output as markdown: tables, ``###`` headings and ``![..](..)`` pictures as they
    are, the rest as text."""
    out, text = [], []

    def flush_text():
        while text and not text[-1].strip():
            text.pop()
        if text:
            out.extend(["```text", *text, "```", ""])
        text.clear()

    for line in output.splitlines():
        s = line.strip()
        if s.startswith(("|", "### ", "![")):
            flush_text()
            out.append(line)
        elif not s and not text:
            out.append("")
        else:
            text.append(line)
    flush_text()
    return "\n".join(out).strip() + "\n"


def page(name: str, doc: str, output: str, argv: list[str]) -> str:
    cmd = " ".join([".venv/bin/python", f"benchmarks/{name}.py", *argv])
    today = datetime.date.today().isoformat()
    machine = f"{os.cpu_count()} cores, {platform.machine()}, Python {platform.python_version()}"
    return (f"# {TITLES.get(name, name)}\n\n"
            f"<!-- Written by `{cmd}`; re-run it to refresh this page. -->\n\n"
            f"As measured on {today} ({machine}) by\n\n<!-- no-test -->\n```sh\n{cmd}\n```\n\n"
            f"What the benchmark measures and against which references (its docstring):\n\n"
            f"```text\n{(doc or '').strip()}\n```\n\n## Output\n\n{as_markdown(output)}")


@contextlib.contextmanager
def docs_page(name: str, doc: str | None):
    """Copy stdout while the benchmark runs; with ``--docs`` in argv, write its docs page."""
    if "--docs" not in sys.argv[1:]:
        yield
        return
    tee = _Tee(sys.stdout)
    sys.stdout = tee
    try:
        yield
    finally:
        sys.stdout = tee.stream
    try:
        from mpi4py import MPI

        if MPI.COMM_WORLD.rank != 0:
            return
    except ImportError:
        pass
    PAGES.mkdir(parents=True, exist_ok=True)
    argv = list(sys.argv[1:])
    path = PAGES / f"{name}.md"
    path.write_text(page(name, doc or "", tee.buffer_.getvalue(), argv))
    print(f"# wrote {path.relative_to(ROOT)}", file=sys.stderr)
