"""Run time against error, drawn: the log-log pictures the benchmarks write beside their tables.

    path = figure_path("rods", docs)     # docs/benchmarks/rods_time_error.png with --docs,
                                         # else out/benchmarks/rods_time_error.png
    time_error_figure(path, panels, title)

A *panel* is ``(title, [series, ...])``; a *series* is a dict with ``label``, ``times`` (s),
``errors`` (relative, positive) and optionally ``marker``, ``line`` (False: points only),
``color``, ``annotate`` (one text per point). Errors at or below round-off (1e-15) are drawn at
1e-15 and say so in the legend. The picture is written with matplotlib's Agg backend (no X
server) and its path printed as a markdown image line, which the docs page keeps.
"""

from __future__ import annotations

import math
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1]
FLOOR = 1e-15


def figure_path(name: str, docs: bool) -> pathlib.Path:
    folder = ROOT / "docs" / "benchmarks" if docs else ROOT / "out" / "benchmarks"
    folder.mkdir(parents=True, exist_ok=True)
    return folder / f"{name}_time_error.png"


def time_error_figure(path: pathlib.Path, panels, title: str, *, columns: int = 3,
                      xlabel: str = "run time [s]", ylabel: str = "relative error") -> None:
    """Write the figure (one log-log axes per panel) and print its markdown image line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(panels)
    cols = min(columns, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.6 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax, (ptitle, series) in zip(axes.flat, panels):
        floored = False
        xs, ys = [], []
        for s in series:
            t = [float(x) for x in s["times"]]
            e = [max(float(x), FLOOR) for x in s["errors"]]
            floored |= any(float(x) <= FLOOR for x in s["errors"])
            style = "-" if s.get("line", True) and len(t) > 1 else "none"
            ax.loglog(t, e, linestyle=style, marker=s.get("marker", "o"), color=s.get("color"),
                      label=s["label"], markersize=s.get("size", 5), linewidth=1.2)
            ys += e
            xs += t
            for x, y, txt in zip(t, e, s.get("annotate") or ()):
                ax.annotate(txt, (x, y), textcoords="offset points", xytext=(4, 3),
                            fontsize=6.5, color=s.get("color") or "0.3")
        if ys:  # at least two decades on each axis, so that slopes read alike
            lo, hi = min(ys), max(ys)
            mid = math.sqrt(lo * hi)
            if hi / lo < 100:
                lo, hi = mid / 10, mid * 10
            ax.set_ylim(lo / 2, hi * 2)
            lo, hi = min(xs), max(xs)
            mid = math.sqrt(lo * hi)
            if hi / lo < 100:
                lo, hi = mid / 10, mid * 10
            ax.set_xlim(lo / 1.5, hi * 1.5)
        ax.set_title(ptitle + (" (errors <= 1e-15 drawn at 1e-15)" if floored else ""),
                     fontsize=8.5)
        ax.set_xlabel(xlabel, fontsize=8)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="major", color="0.85", linewidth=0.6)
        ax.legend(fontsize=6.5, loc="best")
    import textwrap

    fig.suptitle("\n".join(textwrap.wrap(title, int(62 * cols))), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    try:
        shown = path.relative_to(ROOT / "docs" / "benchmarks")
    except ValueError:
        shown = path
    print(f"\n![{title}]({shown})\n")
