"""The section-property calculator.

    python -m crosssections analyze SPEC [SPEC ...] [--json OUT | --json-dir DIR] [--plot DIR]
                                    [--xdmf FILE] [--analyses LIST] [--stress N=..,T=..]
                                    [--force] [--all-ranks-each] [-v | -q]
    python -m crosssections examples
    python -m crosssections schema [--out]
    python -m crosssections --version

SPEC is a JSON or YAML spec (see :mod:`crosssections.spec`) or ``example:NAME`` for a built-in
example (``python -m crosssections examples`` lists them with a line each). The table goes to
standard output (to standard error with ``--json -``, which writes the JSON to standard output).
Several specs run in one process (the forms are compiled once, every later section loads them):
each writes ``DIR/<name>.json`` with ``--json-dir DIR`` and its pictures into ``DIR/<name>/``
with ``--plot DIR``. Under ``mpirun -n N`` several specs are spread over the ranks: each rank
analyses whole specs on its own (spec k on rank k mod N), and rank 0 prints and writes them in
the given order (the same results as one rank, N times the throughput for a batch of small
sections; ``--all-ranks-each`` solves every spec on all ranks instead).

Exit status (:mod:`crosssections.clikit`): 0 done; 2 bad input (one line on standard error,
``crosssections: error: ...``, naming the key and the fix; once under MPI); 3 an internal error
(one line asking for a report; the traceback with ``-v``); 130 interrupted. With several specs
the status is the worst of theirs, and every spec runs. Output paths are checked before any
work; OUT is written atomically, and a run that fails writes ``{"name", "error": {"kind",
"message"}}`` to it, so an older run's results are never left behind as this run's.
``schema`` prints the JSON Schema (draft 2020-12) of specs (:mod:`crosssections.schema.spec`),
with ``--out`` that of the JSON output (:mod:`crosssections.schema.results`).
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys
import time
import traceback
from importlib import resources
from pathlib import Path

from crosssections import clikit
from crosssections.errors import CrossSectionError
from crosssections.table import format_table, stresses_text

__all__ = ["main", "format_table", "example_path", "examples", "EXAMPLES"]

EXAMPLES = ("composite", "cus_box", "blade")
RESULTANTS = ("N", "V1", "V2", "M1", "M2", "T")
log = logging.getLogger("crosssections")


class InputError(CrossSectionError, ValueError):
    """A command-line argument is wrong (exit 2)."""


def example_path(name: str) -> Path:
    if name not in EXAMPLES:
        raise InputError(f"unknown example '{name}'; built-in examples: {list(EXAMPLES)}")
    return Path(str(resources.files("crosssections") / "examples" / f"{name}.yaml"))


def examples() -> dict[str, str]:
    """Built-in example specs: name -> its one-line ``description``."""
    from crosssections.schema import load_yaml

    out = {}
    for n in EXAMPLES:
        p = example_path(n)
        data = load_yaml(p.read_text(), p.name)
        out[n] = " ".join(str(data.get("description") or data.get("name") or "").split())
    return out


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        ours = version("rodfem")  # the distribution that holds crosssections
    except PackageNotFoundError:
        ours = "(not installed)"
    try:
        dx = version("fenics-dolfinx")
    except PackageNotFoundError:  # not installed as a distribution: ask the module
        try:
            import dolfinx
            dx = dolfinx.__version__
        except ImportError:
            dx = "not installed"
    return f"crosssections {ours} (dolfinx {dx})"


def parse_resultants(text: str) -> dict[str, float]:
    """``N=1e5,M1=2e3,T=50`` -> resultants; names, numbers and finiteness checked."""
    out: dict[str, float] = {}
    for item in text.split(","):
        if not item.strip():
            continue
        if "=" not in item:
            raise InputError(f"--stress takes NAME=VALUE pairs ({', '.join(RESULTANTS)}), got "
                             f"{item!r}")
        k, v = (t.strip() for t in item.split("=", 1))
        if k not in RESULTANTS:
            raise InputError(f"--stress: unknown resultant {k!r}; use {', '.join(RESULTANTS)} "
                             "(forces and moments at the origin)")
        if k in out:
            raise InputError(f"--stress: {k} given twice")
        try:
            x = float(v)
        except ValueError as e:
            raise InputError(f"--stress: {k} must be a number, got {v!r}") from e
        if not math.isfinite(x):
            raise InputError(f"--stress: {k} = {v} must be a finite number")
        out[k] = x
    if not out:
        raise InputError("--stress needs at least one NAME=VALUE pair, e.g. --stress N=1e5,T=50")
    return out


def _spec_source(text: str) -> tuple[str, str]:
    """(path of the spec, the name its outputs take)."""
    if text.startswith("example:"):
        name = text[len("example:"):]
        return str(example_path(name)), name
    return text, Path(text).stem or "section"


def _output_names(stems: list[str]) -> list[str]:
    """One output name per spec; repeated stems get -2, -3, ..."""
    seen: dict[str, int] = {}
    out = []
    for s in stems:
        seen[s] = seen.get(s, 0) + 1
        out.append(s if seen[s] == 1 else f"{s}-{seen[s]}")
    return out


def analyze_one(spec: str, args, *, plot_dir: Path | None, xdmf: Path | None,
                resultants: dict | None, comm) -> dict:
    """One spec through the calculator: its JSON (``wall_time`` included) and, on rank 0, the
    files written under ``files``."""
    from crosssections.api import Section

    t0 = time.perf_counter()
    analyses = [a.strip() for a in args.analyses.split(",")] if args.analyses else None
    with Section(spec, comm, force=args.force) as sec:
        res = sec.results(analyses, resultants=resultants)
        d = res.to_dict()
        if resultants:
            from crosssections.results import _jsonable

            d["stresses"] = _jsonable(sec.stresses(resultants))
            est = d.get("error_estimate")
            if est is not None and est["max"] is not None:
                t1 = time.perf_counter()
                e = sec.stress_estimate(resultants)
                if e is not None:
                    est["stresses"] = e
                    est["max"] = max(est["max"], e)
                    est["time"] += time.perf_counter() - t1
        files: list[Path] = []
        if plot_dir is not None:
            from crosssections.plots import plot_section, plot_stresses

            t1 = time.perf_counter()
            files += plot_section(sec, plot_dir)
            if resultants:
                files += plot_stresses(sec, resultants, plot_dir)
            log.info("pictures: %.2f s", time.perf_counter() - t1)
        if xdmf is not None:
            from crosssections.fields import write_xdmf

            files += write_xdmf(sec, xdmf, resultants)
        d["wall_time"] = time.perf_counter() - t0
    d["_files"] = [str(f) for f in files]
    return d


def cmd_analyze(args, rank0: bool, verbose: bool, quiet: bool) -> int:
    from mpi4py import MPI

    comm = MPI.COMM_WORLD
    json_out = args.json
    say = (lambda *a: None) if quiet or not rank0 else (
        clikit.to_stderr if json_out == "-" else print)

    def fail(code: int, message: str, out: Path | None = None, name: str = "") -> int:
        clikit.print_error("crosssections", message, rank=comm.rank,
                           kind="error" if code == clikit.EXIT_INPUT else "internal error")
        if out is not None and rank0:
            try:  # an older run's OUT must not stay behind as if it were this run's
                clikit.write_json_atomic(out, {"name": name, "error": {
                    "kind": "input" if code == clikit.EXIT_INPUT else "internal",
                    "message": clikit.one_line(message)}})
            except OSError:
                pass
        return code

    several = len(args.spec) > 1
    try:
        sources = [_spec_source(s) for s in args.spec]
        names = _output_names([n for _, n in sources])
        if several and json_out is not None:
            raise InputError("--json names one file: with several specs give --json-dir DIR "
                             "(one DIR/<name>.json each)")
        if several and args.xdmf:
            raise InputError("--xdmf names one file: give one spec with --xdmf")
        if json_out is not None and args.json_dir is not None:
            raise InputError("give --json OUT or --json-dir DIR, not both")
        outs: list[Path | None] = [None] * len(sources)
        if json_out not in (None, "-"):
            outs = [clikit.check_output_path(json_out, "--json")]
        elif args.json_dir is not None:
            d = clikit.check_output_path(args.json_dir, "--json-dir", directory=True)
            outs = [d / f"{n}.json" for n in names]
        plot = clikit.check_output_path(args.plot, "--plot", directory=True) if args.plot \
            else None
        xdmf = None
        if args.xdmf:
            xdmf = clikit.check_output_path(args.xdmf, "--xdmf")
            if xdmf.suffix.lower() != ".xdmf":
                raise InputError(f"--xdmf {args.xdmf!r}: give a file name ending in .xdmf")
        resultants = parse_resultants(args.stress) if args.stress else None
    except (InputError, clikit.OutputPathError) as e:
        return fail(clikit.EXIT_INPUT, str(e))
    if rank0 and not quiet and clikit.first_run_notice_wanted():
        clikit.announce_compilation("crosssections: first run on this machine: compiling the "
                                    "forms once (a few seconds each; later runs load them "
                                    "from the cache)")
    # several specs under mpirun: each rank analyses whole specs of its own (round-robin, on
    # MPI.COMM_SELF), rank 0 reports them in order; --all-ranks-each: every spec on all ranks
    spread = several and comm.size > 1 and not args.all_ranks_each
    work = MPI.COMM_SELF if spread else comm

    def attempt(k: int) -> dict:
        """Spec k analysed: ``{"d": OUT, "files": [...]}`` or ``{"code", "message"}``."""
        spec = sources[k][0]
        label = f"{spec}: " if several else ""
        pdir = None if plot is None else (plot / names[k] if several else plot)
        try:
            if several:
                log.info("%s", spec)
            d = analyze_one(spec, args, plot_dir=pdir, xdmf=xdmf, resultants=resultants,
                            comm=work)
        except CrossSectionError as e:
            return {"code": clikit.EXIT_INPUT, "message": label + str(e)}
        except Exception as e:  # anything else is our bug: say so in one line
            if verbose and (rank0 or spread):
                traceback.print_exc()
            return {"code": clikit.EXIT_INTERNAL, "message": (
                f"{label}{type(e).__name__}: {e} -- this is a bug in crosssections; please "
                "report it with the spec (run with -v for the traceback)")}
        return {"d": d, "files": d.pop("_files")}

    def report(k: int, r: dict) -> int:
        """Spec k's outcome written and printed (on rank 0; the other ranks only count)."""
        out = outs[k] if k < len(outs) else None
        if "code" in r:
            return fail(r["code"], r["message"], out, names[k])
        if not rank0:
            return clikit.EXIT_OK
        d = r["d"]
        if several and not quiet:
            say(f"== {sources[k][0]}")
        say(format_table(d))
        if "stresses" in d:
            say("")
            say(stresses_text(d))
        if json_out == "-":
            sys.stdout.write(clikit.json_text(d) + "\n")
            sys.stdout.flush()
        elif out is not None:
            clikit.write_json_atomic(out, d, indent=2)
            say(f"\nwrote {out}")
        for f in r["files"]:
            say(f"wrote {f}")
        say(f"wall time {d['wall_time']:.2f} s")
        if several:
            say("")
        return clikit.EXIT_OK

    worst = clikit.EXIT_OK
    try:
        if not spread:
            for k in range(len(sources)):
                worst = max(worst, report(k, attempt(k)))
            return worst
        mine = {k: attempt(k) for k in range(comm.rank, len(sources), comm.size)}
    except KeyboardInterrupt:
        return 130
    done: dict[int, dict] = {}
    for part in comm.gather(mine, root=0) or []:
        done.update(part)
    if rank0:
        for k in sorted(done):
            worst = max(worst, report(k, done[k]))
    return int(comm.bcast(worst, root=0))


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="crosssections", description="Section-property calculator "
                                "(dolfinx): weighted properties, torsion, shear, 6x6 matrices.")
    p.add_argument("--version", action="version", version=_version())
    sub = p.add_subparsers(dest="command", required=True)
    a = sub.add_parser("analyze", help="analyse section specs (JSON or YAML)")
    a.add_argument("spec", nargs="+", help="spec file(s), or example:NAME for a built-in example "
                   "(several: run in one process, the forms compiled once)")
    a.add_argument("--json", metavar="OUT", help="write all properties to this JSON file ('-': "
                   "to standard output, the table then to standard error)")
    a.add_argument("--json-dir", metavar="DIR", help="write DIR/<name>.json for every spec")
    a.add_argument("--plot", metavar="DIR", help="write PNGs (section, warping, shear stress; "
                   "with --stress the stresses) here (several specs: DIR/<name>/)")
    a.add_argument("--xdmf", metavar="FILE", help="write the section's fields (warping; with "
                   "--stress the stresses) to FILE.xdmf (+ .h5), for ParaView or meshio")
    a.add_argument("--analyses", help="comma-separated subset: weighted, torsion, shear, "
                   "warping, mass, classical, stiffness, design, anisotropic (default: all; "
                   "sections with orthotropic or anisotropic materials, fibre angles or plies "
                   "always use the anisotropic analysis)")
    a.add_argument("--stress", metavar="N=..,V1=..,V2=..,M1=..,M2=..,T=..",
                   help="also compute stresses for these resultants at the origin")
    a.add_argument("--force", action="store_true", help="mesh even when the size estimate is "
                   "above what this machine can hold")
    a.add_argument("--all-ranks-each", action="store_true", help="several specs under mpirun: "
                   "analyse every spec on all ranks in turn (default: each rank analyses whole "
                   "specs of its own, round-robin, and rank 0 reports them in order)")
    g = a.add_mutually_exclusive_group()
    g.add_argument("-v", "--verbose", action="store_true", help="log progress (meshing, each "
                   "analysis with its time); tracebacks of internal errors")
    g.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    sub.add_parser("examples", help="list the built-in example specs")
    sc = sub.add_parser("schema", help="print the JSON Schema (draft 2020-12) of spec files")
    sc.add_argument("--out", action="store_true", help="the schema of the JSON output "
                    "(--json OUT) instead")
    return p


def _configure_logging(level: int, rank0: bool) -> None:
    """The library's log records on standard error as ``crosssections: ...`` (rank 0 only),
    at ``level``; the root logger is left alone (a program that calls :func:`main` keeps its
    own logging)."""
    lg = logging.getLogger("crosssections")
    for h in list(lg.handlers):
        if getattr(h, "_crosssections_cli", False):
            lg.removeHandler(h)
    h = clikit.StderrLines()
    h.setFormatter(logging.Formatter("crosssections: %(message)s"))
    h._crosssections_cli = True  # type: ignore[attr-defined]
    lg.addHandler(h)
    lg.setLevel(level if rank0 else logging.CRITICAL)
    lg.propagate = False


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (kept for callers of the former name)."""
    return _parser()


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    from mpi4py import MPI

    rank0 = MPI.COMM_WORLD.rank == 0
    verbose = getattr(args, "verbose", False)
    quiet = getattr(args, "quiet", False)
    _configure_logging(logging.INFO if verbose else logging.ERROR if quiet else logging.WARNING,
                       rank0)
    if args.command == "schema":
        if args.out:
            from crosssections.schema.results import output_json_schema as schema
        else:
            from crosssections.schema.spec import spec_json_schema as schema
        if rank0:
            print(json.dumps(schema(), indent=1))
        return clikit.EXIT_OK
    if args.command == "examples":
        if rank0:
            for name, text in examples().items():
                print(f"example:{name:10s} {text}")
        return clikit.EXIT_OK
    try:
        return cmd_analyze(args, rank0, verbose, quiet)
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
