"""Command line: ``rodfem run SCENE [--json OUT] [--model solid]`` (also ``python -m rodfem``).

Exit status (:mod:`crosssections.clikit`): 0 converged; 1 the solve did not converge (the last
converged state is written to OUT); 2 bad input (one line on stderr naming the key and the fix;
OUT, if asked for, says so instead of keeping an older run's results); 3 internal error (one
line asking for a report, the traceback with ``-v``). Under ``mpirun`` every message is printed
once, by rank 0.
"""

from __future__ import annotations

import argparse
import json
import logging
import pathlib
import sys
import traceback

from crosssections import clikit

__all__ = ["main"]


def _version() -> str:
    from crosssections._stack import installed_version
    from rodfem import __version__
    dx = installed_version()
    if dx is None:  # not installed as a distribution: ask the module
        try:
            import dolfinx
            dx = dolfinx.__version__
        except ImportError:
            dx = "not installed"
    return f"rodfem {__version__} (dolfinx {dx})"


def _parser():
    p = argparse.ArgumentParser(prog="rodfem", description="Geometrically exact rods: run scenes.")
    p.add_argument("--version", action="version", version=_version())
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a scene (YAML or JSON)")
    r.add_argument("scene", nargs="?", help="scene file, or example:NAME for a built-in example "
                   "(see: rodfem examples)")
    r.add_argument("--example", help="run the built-in example NAME (the same as example:NAME)")
    r.add_argument("--json", dest="json_out", metavar="OUT",
                   help="write the results as JSON to OUT ('-': to standard output)")
    r.add_argument("--model", help="run the scene with this model instead of its own "
                   "(cosserat, kirchhoff, or solid: the same beam as a 3D solid)")
    r.add_argument("--output-dir", help="folder for the scene's output files (default: the "
                   "scene's folder; the current folder for a built-in example)")
    r.add_argument("--progress", choices=("auto", "on", "off"), default="auto",
                   help="progress bar on stderr (auto: when stderr is a terminal)")
    r.add_argument("--force", action="store_true", help="run even when the size estimate is "
                   "above what this machine can hold")
    g = r.add_mutually_exclusive_group()
    g.add_argument("-v", "--verbose", action="store_true", help="log solver steps and size "
                   "estimates; tracebacks of internal errors")
    g.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    sub.add_parser("examples", help="list the built-in example scenes")
    sc = sub.add_parser("schema", help="print the JSON Schema (draft 2020-12) of scene files")
    sc.add_argument("--out", action="store_true", help="the schema of OUT (the results JSON) "
                    "instead")
    return p


def example_path(name: str) -> pathlib.Path:
    return pathlib.Path(__file__).parent / "examples" / f"{name}.yaml"


def examples() -> dict[str, str]:
    """Built-in example scenes: name -> its one-line ``description``."""
    from crosssections.schema import load_yaml
    out = {}
    for p in sorted((pathlib.Path(__file__).parent / "examples").glob("*.yaml")):
        data = load_yaml(p.read_text(), p.name)
        out[p.stem] = str(data.get("description") or data.get("name") or "")
    return out


def _summary(res: dict) -> str:
    from crosssections.units import Units, label
    u = res.get("units")
    units = Units(**u) if isinstance(u, dict) else None
    L = label("length", units)
    L = f" {L}" if L else ""
    tip = (res.get("tip") or {}).get("position")
    lam = res.get("load_factor")
    its = res.get("newton_iterations",
                  sum(s.get("newton_iterations", 0) for s in res.get("steps", [])))
    lines = [f"converged: {res.get('converged')}   load factor: "
             f"{'-' if lam is None else f'{lam:.6g}'}   steps: {len(res.get('steps', []))}   "
             f"Newton iterations: {its}"]
    axes = res.get("section_axes")
    if axes:
        lines.append("section axes at the start: d1 = " + _v(axes["d1"]) + ", d2 = "
                     + _v(axes["d2"]) + ", d3 = " + _v(axes["d3"]))
    if tip is not None:
        lines.append("tip position: [" + ", ".join(f"{v:.8g}" for v in tip) + "]" + L)
    if res.get("planar"):
        lines.append(res["planar_note"])
    fr = res.get("frame")
    if fr and not res.get("campbell"):
        lines.append(f"rotating frame: {fr['rpm']:.6g} rpm about {_v(fr['axis'])} through "
                     f"{_v(fr['origin'])}")
    if res.get("campbell"):
        pts = res["campbell"]
        lines.append("Campbell diagram [Hz], rpm: " + " | ".join(pts[0]["labels"]))
        lines += [f"  {p['rpm']:9.4g}: " + "  ".join(f"{f:10.5g}" for f in p["frequencies_hz"])
                  for p in pts]
    elif res.get("frequencies_hz"):
        T = label("time", units)
        lines.append(f"frequencies [{'1/' + T if T else 'Hz'}]: "
                     + ", ".join(f"{v:.6g}" for v in res["frequencies_hz"]))
    if "history" in res and "t" in res:
        T = label("time", units)
        lines.append(f"time reached: {res['t']:.6g}{' ' + T if T else ''} in "
                     f"{res.get('time_steps')} steps ({res.get('step_cuts', 0)} cut)")
    if "buckling" in res:
        f = res["buckling"]["critical_load_factors"]
        lines.append("critical load factors: " + ", ".join(f"{v:.8g}" for v in f))
    lines += _accuracy_lines(res)
    for w in res.get("warnings", []):
        lines.append(f"warning: {w}")
    if res.get("message"):
        lines.append(res["message"])
    lines.append(f"wall time: {res.get('wall_time', float('nan')):.3f} s")
    return "\n".join(lines)


#: OUT ``error_estimate`` keys in the order the summary prints them, with their labels
_ESTIMATED = (("tip", "position", "tip position"), ("tip", "rotation", "tip rotation"),
              (None, "reactions", "reactions"), (None, "frequencies_hz", "frequencies"),
              (None, "critical_load_factors", "critical load factors"),
              (None, "limit_load_factor", "limit load factor"))


def _accuracy_lines(res: dict) -> list[str]:
    """The error estimate (relative, per key) and the refinement of ``accuracy``."""
    lines = []
    est = res.get("error_estimate")
    if est:
        parts = []
        for group, k, label in _ESTIMATED:
            v = (est.get(group) or {}).get(k) if group else est.get(k)
            if v is not None:
                parts.append(f"{label} {v:.2g}")
        for name, r in (est.get("rods") or {}).items():  # a structure: each rod's tip
            parts.append(f"{name} tip {r.get('position', 0.0):.2g} / {r.get('rotation', 0.0):.2g}")
        how = "h/2" if est.get("method") == "h/2" else "Richardson, 3 meshes"
        lines.append(f"error estimate ({how}, relative): " + (", ".join(parts) or "-")
                     + f"   [{est.get('time', 0.0):.2f} s]")
        if est.get("note"):
            lines.append(f"  {est['note']}")
    acc = res.get("accuracy")
    if acc:
        last = acc["levels"][-1] if acc.get("levels") else {}
        where = (f"{last['elements']} elements, degree {last['degree']}" if "elements" in last
                 else f"size {last.get('size', float('nan')):.4g}")
        lines.append(f"accuracy {acc['tol']:.2g}: {'reached' if acc['reached'] else 'NOT reached'}"
                     f" in {len(acc.get('levels', []))} levels ({where}, {last.get('dofs')} dofs,"
                     f" {acc.get('time', 0.0):.2f} s)")
    return lines


def _v(x) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in x) + "]"


def _scene_source(args):
    """(scene path, output folder) from SCENE, example:NAME or --example NAME."""
    name = args.example
    scene = args.scene
    if scene is not None and str(scene).startswith("example:"):
        name = str(scene)[len("example:"):]
        scene = None
    if name is not None:
        path = example_path(name)
        if not path.exists():
            raise _InputError(f"no example {name!r}; available: {', '.join(examples())}")
        return path, args.output_dir if args.output_dir is not None else "."
    if scene is None:
        raise _InputError("give a scene file, example:NAME or --example NAME")
    return scene, args.output_dir


class _InputError(Exception):
    pass


def _write_out(path: str, data: dict, rank0: bool) -> None:
    if not rank0:
        return
    if path == "-":
        sys.stdout.write(json.dumps(data, indent=1, default=clikit.json_default) + "\n")
        sys.stdout.flush()
    else:
        clikit.write_json_atomic(path, data)


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    from mpi4py import MPI
    rank0 = MPI.COMM_WORLD.rank == 0
    verbose = getattr(args, "verbose", False)
    quiet = getattr(args, "quiet", False)
    logging.basicConfig(level=logging.INFO if verbose and rank0 else logging.WARNING,
                        format="rodfem: %(message)s", handlers=[clikit.StderrLines()])
    if args.command == "schema":
        from rodfem.schema import scene_json_schema
        from rodfem.schema.out import out_json_schema
        if rank0:
            print(json.dumps(out_json_schema() if args.out else scene_json_schema(), indent=1))
        return clikit.EXIT_OK
    if args.command == "examples":
        if rank0:
            for name, text in examples().items():
                print(f"example:{name:10s} {text}")
        return clikit.EXIT_OK
    return _run(args, rank0, verbose, quiet)


def _run(args, rank0: bool, verbose: bool, quiet: bool) -> int:
    from crosssections.errors import MeshError, NotPositiveDefiniteError, SpecError
    from rodfem.errors import SceneError
    json_out = args.json_out
    # the summary goes to stderr when OUT goes to stdout
    say = (lambda *a: None) if quiet or not rank0 else (
        clikit.to_stderr if json_out == "-" else print)

    def fail(code: int, message: str, kind: str = "error") -> int:
        clikit.print_error("rodfem", message, rank=0 if rank0 else 1, kind=kind)
        if json_out not in (None, "-"):
            try:  # an older run's OUT must not stay behind as if it were this run's
                _write_out(json_out, {"converged": False, "error": {
                    "kind": "input" if code == clikit.EXIT_INPUT else "internal",
                    "message": clikit.one_line(message)}}, rank0)
            except OSError:
                pass
        return code

    try:
        scene, out_dir = _scene_source(args)
        if json_out not in (None, "-"):
            clikit.check_output_path(json_out, "--json")
        if out_dir is not None:
            clikit.check_output_path(out_dir, "--output-dir", directory=True)
    except (_InputError, clikit.OutputPathError) as exc:
        return fail(clikit.EXIT_INPUT, str(exc))
    show = args.progress == "on" or (args.progress == "auto" and sys.stderr.isatty()
                                     and not quiet)
    try:
        from rodfem.scene import run_scene
        from rodfem.solver import ProgressBar
        if not quiet and rank0 and clikit.first_run_notice_wanted():
            clikit.announce_compilation("rodfem: first run on this machine: compiling the "
                                        "forms once (tens of seconds; later runs load them "
                                        "from the cache)")
        res = run_scene(scene, progress=ProgressBar(enabled=show) if show else None,
                        output_dir=out_dir, model=args.model, force=args.force)
    except (SceneError, clikit.OutputPathError) as exc:
        return fail(clikit.EXIT_INPUT, str(exc))
    except (SpecError, MeshError, NotPositiveDefiniteError) as exc:  # the section's input
        return fail(clikit.EXIT_INPUT, f"section: {exc}")
    except KeyboardInterrupt:
        return 130
    except Exception as exc:  # anything else is our bug: say so in one line
        if verbose and rank0:
            traceback.print_exc()
        return fail(clikit.EXIT_INTERNAL, f"{type(exc).__name__}: {exc} -- this is a bug in "
                    "rodfem; please report it with the scene (run with -v for the traceback)",
                    kind="internal error")
    say(_summary(res))
    if json_out is not None:
        _write_out(json_out, res, rank0)
        if json_out != "-":
            say(f"wrote {json_out}")
    return clikit.EXIT_OK if res.get("converged") else clikit.EXIT_NOT_CONVERGED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
