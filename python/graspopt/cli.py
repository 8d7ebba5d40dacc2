"""The ``graspopt`` command line.

    graspopt solve FILE [--out DIR [--into-existing]] [--threads N] [--exhaustive] [--subsample N --seed S]
                        [--time-limit SECONDS] [--quiet] [--no-figures] [--no-bracket]
    graspopt evaluate FILE (--base X Y [Z] | --palm K) --points I J ... [--out DIR [--into-existing]] [--quiet]
                           [--no-figures]
    graspopt validate FILE

Exit status: 0 success, 1 no candidate feasible (result.json still written),
2 a bad scenario file or option, 3 stopped at --time-limit (result.json "stopped"),
4 an internal failure of the core (a defect, e.g. a vertex LP that failed numerically), 130 interrupted (Ctrl-C; during a solve a "stopped" result.json is written),
143 terminated (SIGTERM; nothing half-written, no staging folder left). A closed stdout (`| head`) drops
the rest of the text only: the run finishes and exits with its own status, silently.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import signal
import sys
import time
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from . import _core
from .output_files import OutputError, OutputFolder, output_file
from .progress import ProgressBar
from .result_json import (clean, evaluation_dict, joint_units, point_dim, reference_json, result_dict, rho_unit,
                          split_per_finger, torque_ratios, write_json_atomic, write_values_csv)
from .result_json import actuator_torques, bracket_json, couplings, joint_names, object_frame_json, refined_json
from .scale_check import scale_warnings
from .scenario_file import ScenarioError, load_file

EXIT_OK, EXIT_INFEASIBLE, EXIT_BAD_INPUT, EXIT_STOPPED, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 4, 130
EXIT_TERMINATED = 128 + signal.SIGTERM


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse's exit status (2), without its usage lines: --help has them
        self.exit(EXIT_BAD_INPUT, _option_error(self.prog, message))


def _option_error(command: str, message: str) -> str:
    """An option error as GNU tools print one: the command, what is wrong, and where to read more."""
    return f"{command}: error: {message}\nTry '{command} --help' for more information.\n"


INT_MAX = 2**31 - 1  # the core's counts, seeds and indices are C ints


def _non_negative_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {v}")
    return v


def cmake_dir() -> Path:
    """The installed C++ library's CMake package: graspopt/lib/cmake/graspopt inside this Python package."""
    return Path(__file__).resolve().parent / "lib" / "cmake" / "graspopt"


class _PrintAndExit(argparse.Action):
    """Like argparse's version action: print `text()` and exit 0."""

    def __init__(self, option_strings, dest, text, **kwargs):
        super().__init__(option_strings, dest, **kwargs)
        self.text = text

    def __call__(self, parser, namespace, values, option_string=None):
        print(self.text())
        parser.exit(EXIT_OK)


def _c_int(text: str) -> int:
    """A count, seed or index the core takes as a C int (beyond it the binding raised a TypeError)."""
    v = _non_negative_int(text)
    if v > INT_MAX:
        raise argparse.ArgumentTypeError(f"expected an integer from 0 to {INT_MAX}, got {text}")
    return v


def _positive_int(text: str) -> int:
    value = _non_negative_int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return value


def _top_count(text: str) -> int:
    _c_int(text)
    return _positive_int(text)


def _finite_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


def _time_limit(text: str) -> float:
    v = _finite_float(text)
    if v <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got {text!r}")
    return v


# Limits checked when a file is loaded, before any work (docs/scenario-format.md, "The command line").
MAX_CANDIDATES = 10**9     # the paper's Case II has 22.9 M; step 1 and the bound scale with it
THREADS_PER_CORE = 4       # more threads than this only oversubscribe the cores


def _check_size(scenario, args, subsample: int = 0) -> None:
    """Refuse, before any work, a search space beyond --max-candidates, saying what it would need."""
    n = scenario.candidate_count
    searched = min(n, subsample) if subsample else n
    if searched > args.max_candidates:
        bases = len(scenario.search.bases)
        raise _OptionError(f"{args.file}: the search space has {n:,} candidates ({bases:,} bases x {n // bases:,} point "
                           f"tuples), more than --max-candidates {args.max_candidates:,}; raise the limit to solve it "
                           "anyway, or make the base grid or the candidate points coarser")


def _cap_threads(threads: int) -> int:
    cores = os.cpu_count() or 1
    cap = THREADS_PER_CORE * cores
    if threads > cap:
        print(f"graspopt: note: {threads} threads capped at {cap} ({THREADS_PER_CORE} per core, {cores} cores)",
              file=sys.stderr)
        return cap
    return threads


INTO_EXISTING_HELP = ("let --out be a folder that holds files graspopt did not write: they are left as they are, and "
                      "only graspopt's own files (result.json and the figures) are replaced")


def make_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="graspopt", description="Optimal grasps under required acceleration and equilibrium-force "
                                             "sets (Watanabe & Yoshikawa 2003).")
    p.add_argument("--version", action="version", version=f"graspopt {_core.__version__}")
    p.add_argument("--cmakedir", action=_PrintAndExit, nargs=0, text=lambda: str(cmake_dir()),
                   help="print the folder of graspopt's CMake package (find_package(graspopt) with -Dgraspopt_DIR=...)")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    s = sub.add_parser("solve", help="solve a scenario file: write DIR/result.json and figures")
    s.add_argument("file", metavar="FILE", help="scenario file (TOML, see docs/scenario-format.md)")
    s.add_argument("--out", metavar="DIR", help="output folder (default: results/<scenario name>); graspopt "
                   "replaces only its own files in it, and refuses a folder holding others")
    s.add_argument("--into-existing", action="store_true", help=INTO_EXISTING_HELP)
    s.add_argument("--threads", type=_non_negative_int, metavar="N", help="threads (0: every core; default: the file's solver.threads)")
    s.add_argument("--exhaustive", action="store_true", default=None, help="solve every feasible candidate instead of branch and bound")
    s.add_argument("--subsample", type=_c_int, metavar="N", help="search only N candidates drawn at random")
    s.add_argument("--seed", type=_c_int, metavar="S", help="seed of the subsample")
    s.add_argument("--epsilon", type=_finite_float, metavar="E", help="tie tolerance of the bound (default: the file's solver.epsilon, itself 1e-9 by default)")
    s.add_argument("--quiet", action="store_true", help="no progress bar and no summary (errors still go to stderr)")
    s.add_argument("--no-figures", action="store_true", help="write result.json only")
    s.add_argument("--no-bracket", action="store_true",
                   help="spatial: solve with the file's friction pyramid only, not both (result.json without 'bracket')")
    s.add_argument("--refine", action="store_true",
                   help="refine the grid optimum continuously (the base or palm position and each contact on its side "
                        "or face) and add result.json's 'refined'")
    s.add_argument("--top", type=_top_count, metavar="K", default=1,
                   help="prove the K best grasps, not only the optimum (result.json's 'top'; default 1)")
    s.add_argument("--values", metavar="CSV",
                   help="write every feasible candidate's value ρ_C, or the bound that ruled it out, to this CSV file "
                        "(a new or a regular file, not one of the run's own)")
    s.add_argument("--max-candidates", type=_positive_int, metavar="N", default=MAX_CANDIDATES,
                   help=f"refuse a search space of more than N candidates before any work (default {MAX_CANDIDATES:.0e})")
    s.add_argument("--time-limit", type=_time_limit, metavar="SECONDS",
                   help="stop the search after SECONDS: result.json 'stopped' with the best grasp so far and a proven "
                        "lower bound on rho (exit 3)")

    e = sub.add_parser("evaluate", help="evaluate one candidate grasp (step 1 and Subproblem 1)")
    e.add_argument("file", metavar="FILE", help="scenario file (TOML, see docs/scenario-format.md)")
    where = e.add_mutually_exclusive_group(required=True)
    where.add_argument("--base", type=_finite_float, nargs="+", metavar="X",
                       help="base position: X Y (planar), X Y Z (spatial, the palm unturned)")
    where.add_argument("--palm", type=_c_int, metavar="K",
                       help="spatial: the K-th palm placement of the file's search (position and rotation)")
    e.add_argument("--points", type=_c_int, nargs="+", metavar="I", required=True,
                   help="candidate point index per finger")
    e.add_argument("--out", metavar="DIR", help="write DIR/result.json, grasp.png and worst_case.png (default: nothing "
                   "written); graspopt replaces only its own files in it, and refuses a folder holding others")
    e.add_argument("--into-existing", action="store_true", help=INTO_EXISTING_HELP)
    e.add_argument("--quiet", action="store_true", help="no summary (errors still go to stderr)")
    e.add_argument("--no-figures", action="store_true", help="with --out: write result.json only")

    d = sub.add_parser("diagnose", help="why candidates fail step 1: counts by rule x finger x pose, with examples")
    d.add_argument("file", metavar="FILE", help="scenario file (TOML, see docs/scenario-format.md)")
    d.add_argument("--examples", type=_c_int, default=3, metavar="K",
                   help="example failures shown per rule (default 3)")
    d.add_argument("--json", metavar="PATH", help="also write the counts and examples as JSON to PATH (a new or a "
                                                  "regular file)")
    d.add_argument("--max-candidates", type=_positive_int, metavar="N", default=MAX_CANDIDATES,
                   help=f"refuse a search space of more than N candidates before any work (default {MAX_CANDIDATES:.0e})")
    v = sub.add_parser("validate", help="load and check a scenario file, nothing solved: exit 0, or 2 naming the field")
    v.add_argument("file", metavar="FILE", help="scenario file (TOML, see docs/scenario-format.md)")
    return p


# ----------------------------------------------------------------------------------------------- summary
def _fmt_vec(v) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in clean(v)) + ")"


def placement(scenario, grasp) -> str:
    """Where the hand is: "base at (x, y)", or in space "base at (x, y, z), palm turned ..." (one position can
    carry several palm orientations, so a spatial grasp is named by both). grasp: a Candidate or a refined grasp."""
    return f"base at {_fmt_vec(np.asarray(grasp.base)[:point_dim(scenario)])}" + _palm_turn(scenario, grasp)


def describe_grasp(scenario, ev, indent: str = "  ") -> list[str]:
    d = point_dim(scenario)
    lines = [indent + placement(scenario, ev.candidate)]
    for i, (finger, track) in enumerate(zip(scenario.hand.fingers, ev.fingers)):
        k = ev.candidate.points[i]
        p = np.asarray(scenario.object.candidates[k].point)[:d]
        name = finger.name or f"finger {i + 1}"
        text = f"{indent}{name}: fingertip on point {k} at {_fmt_vec(p)}"
        if scenario.space == _core.Space.SPATIAL:  # a link envelops a sharp edge, at the contact's point
            env = [f"link {c.link + 1} envelops an edge at {_fmt_vec(np.asarray(c.point)[:d])}"
                   for c in track.reference.contacts if c.kind == _core.ContactKind.ENVELOPING]
        else:
            env = [f"link {link + 1} envelops object vertex {v} at {_fmt_vec(np.asarray(scenario.object.vertices[v])[:d])}"
                   for link, v in enumerate(track.reference.enveloping) if v >= 0]
        if env:
            text += "; " + ", ".join(env)
        lines.append(text)
    return lines


def _palm_turn(scenario, grasp) -> str:
    """Spatial: the palm's rotation as an angle about an axis (nothing for the identity, nor in the plane)."""
    if scenario.space != _core.Space.SPATIAL:
        return ""
    R = np.asarray(grasp.rotation, dtype=float)
    angle = math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2)))
    if angle < 1e-9:
        return ", palm unturned"
    if math.pi - angle < 1e-6:  # a half turn: the axis from R + I's largest column
        col = (R + np.eye(3))[:, int(np.argmax(np.diag(R)))]
        axis = col / np.linalg.norm(col)
    else:
        axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (2 * math.sin(angle))
    return f", palm turned {math.degrees(angle):.4g}° about {_fmt_vec(axis)}"


def _worst_lines(scenario, ev) -> list[str]:
    pose, a, w = ev.worst
    torques, _, _ = split_per_finger(scenario, ev)
    acc = np.asarray(scenario.sets.accelerations[pose][a])
    wr = np.asarray(scenario.sets.wrenches[pose][w].wrench)
    units = joint_units(scenario)
    mixed = any(u != "N·m" for per in units for u in per)  # a prismatic joint's value is a force: each says its unit
    tau = "; ".join(f"{f.name or i + 1}: " + ", ".join(f"{t:+.4f}" + (f" {u}" if mixed else "") for t, u in zip(ts, us))
                    for i, (f, ts, us) in enumerate(zip(scenario.hand.fingers, torques, units)))
    lines = [f"  worst case: pose {pose}, acceleration vertex {a} {_fmt_vec(acc)}, wrench vertex {w} {_fmt_vec(wr)}",
             f"  torques there: {tau}" if mixed else f"  torques there (N·m): {tau}"]
    names = joint_names(scenario)
    for c, t in zip(couplings(scenario), actuator_torques(scenario, torques)):
        lines.append(f"  one actuator drives {names[c['leader_finger']][c['leader_joint']]} and "
                     f"{names[c['follower_finger']][c['follower_joint']]} (<mimic>, multiplier {c['multiplier']:g}): "
                     f"τ_leader + {c['multiplier']:g} τ_follower = {t:+.4f} "
                     f"{joint_units(scenario)[c['leader_finger']][c['leader_joint']]}")
    ratios = torque_ratios(scenario, torques)
    if ratios is not None:
        followers = {(c["follower_finger"], c["follower_joint"]) for c in couplings(scenario)}
        lines.append("  |τ| / τ_max there: " + "; ".join(
            f"{f.name or i + 1}: " + ", ".join("its leader's actuator" if (i, k) in followers else
                                               "no limit" if r is None else f"{r:.4f}" for k, r in enumerate(rs))
            for i, (f, rs) in enumerate(zip(scenario.hand.fingers, ratios))))
    return lines


def _stats_line(st: dict, both_seconds: Optional[float] = None) -> str:
    """The search's statistics; both_seconds: the wall time of the bracket's two searches, said instead of the
    one search's own time."""
    rej = ", ".join(f"{k} {v}" for k, v in sorted(st["rejected"].items()))
    took = f"{st['seconds']:.2f} s" if both_seconds is None else f"{both_seconds:.2f} s for both searches"
    return (f"  {st['candidates']} candidates, {st['feasible']} feasible ({st['enveloping']} enveloping), "
            f"rejected: {rej or 'none'}; {st['lp_solves']} LPs, {st['eliminated']} eliminated by the bound; "
            f"{st['method']}, {st['threads']} thread{'' if st['threads'] == 1 else 's'}, {took}")


def _say(quiet: bool, text: str = ""):
    if not quiet:
        print(text)


# ----------------------------------------------------------------------------------------------- commands
def _load(path: str):
    """The scenario, read by the core. The reader is C++ and hears no signal until it returns, and nothing has
    been written yet: while it reads, Ctrl-C and SIGTERM end graspopt at once (the shell sees 130 and 143)."""
    with _default_signals(signal.SIGINT, signal.SIGTERM):
        loaded = load_file(path)
    for warning in scale_warnings(loaded.scenario):  # a valid file, but a figure that looks like a unit slip
        print(f"graspopt: warning: {path}: {warning}", file=sys.stderr)
    return loaded


@contextlib.contextmanager
def _default_signals(*signums):
    previous = {}
    try:
        for s in signums:
            previous[s] = signal.signal(s, signal.SIG_DFL)
    except ValueError:  # not the main thread: the caller's handlers stay
        pass
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def _default_out(scenario) -> Path:
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in scenario.name)
    if set(safe) <= {"."}:  # "", "." and ".." would name results/ itself or its parent
        safe = "scenario"
    return Path("results") / safe


class _CtrlC:
    """During a solve, the first Ctrl-C asks the search to stop (the progress callback returns False) so that
    what it found is written; a second one raises KeyboardInterrupt at once."""

    def __init__(self):
        self.hit = False
        self.previous = None

    def _handler(self, signum, frame):
        if self.hit:
            raise KeyboardInterrupt
        self.hit = True

    def __enter__(self):
        try:
            self.previous = signal.signal(signal.SIGINT, self._handler)
        except ValueError:  # not the main thread
            self.previous = None
        return self

    def __exit__(self, *exc):
        if self.previous is not None:
            signal.signal(signal.SIGINT, self.previous)
        return False


def _cmd_solve(args) -> int:
    loaded = _load(args.file)
    sc = loaded.scenario
    opts = dict(loaded.solver)
    if args.threads is not None:
        opts["threads"] = args.threads
    if args.exhaustive:
        opts["exhaustive"] = True
    if args.subsample is not None:
        opts["subsample"] = args.subsample
    if args.seed is not None:
        if not opts.get("subsample"):
            raise _OptionError("--seed: only meaningful with --subsample N (N > 0)")
        opts["seed"] = args.seed
    if args.epsilon is not None:
        if args.epsilon < 0:
            raise _OptionError("--epsilon: expected a non-negative number")
        opts["epsilon"] = args.epsilon
    opts["threads"] = _cap_threads(opts["threads"])
    if args.time_limit is not None:
        opts["time_limit"] = args.time_limit
    _check_size(sc, args, opts.get("subsample", 0))
    out_dir = Path(args.out) if args.out else _default_out(sc)
    with OutputFolder(out_dir, into_existing=args.into_existing) as folder:  # every output path checked before any work
        values = None if args.values is None else output_file(args.values, "--values", scenario=args.file,
                                                              folder=folder)
        return _solve_into(args, loaded, opts, folder, values)


def _solve_into(args, loaded, opts: dict, folder: OutputFolder, values: Optional[Path]) -> int:
    sc = loaded.scenario
    bar = ProgressBar(enabled=not args.quiet, unit=rho_unit(sc))
    bracket = sc.space == _core.Space.SPATIAL and not args.no_bracket

    with _CtrlC() as ctrl_c:
        def progress(done, total, incumbent, phase):
            bar(done, total, incumbent, phase)
            return not ctrl_c.hit

        limit, started = opts.get("time_limit", 0.0), time.monotonic()

        def run(scenario, first: bool = True):
            # --time-limit bounds the whole command: the bracket's second search gets what the first left
            left = limit if first or not limit else max(1e-3, limit - (time.monotonic() - started))
            return _core.solve(scenario, threads=opts["threads"], exhaustive=opts["exhaustive"], epsilon=opts["epsilon"],
                               subsample=opts["subsample"], seed=opts["seed"], progress=progress,
                               top=args.top if first else 1, keep_values=first and args.values is not None,
                               per_base=first and not args.no_figures and sc.space == _core.Space.PLANAR,  # planar map
                               time_limit=left)

        try:
            if bracket:  # two searches: the bar says which one it follows
                bar.next_search(f"1/2 {_pyramid_name(sc.cones.approximation)}")
            result = run(sc)
            other = None  # the search with the other pyramid, for the bracket
            if bracket and not ctrl_c.hit and result.status in ("optimal", "infeasible"):
                bar.next_search(f"2/2 {_pyramid_name(_other_pyramid(sc))}")
                other = run(sc.with_cone_approximation(_other_pyramid(sc)), first=False)
            searched = time.monotonic() - started  # the wall time of both searches, which the summary gives
        finally:
            bar.close()
    stopped = result.status in ("stopped", "interrupted")
    reason = None
    if ctrl_c.hit:
        reason = "interrupted by Ctrl-C (SIGINT) before the optimum was proved"
    ref = reference_json(sc)
    data = result_dict(sc, result, source=str(args.file), reference=ref, options=opts, reason=reason if stopped else None)
    data["object_frame"] = object_frame_json(loaded)
    if bracket and ctrl_c.hit and not stopped:  # the file's pyramid is proved, the bracket is not
        stopped = True
        reason = _bracket_interrupted(sc, result, data)
    bracket_note = None
    if other is not None and not ctrl_c.hit:
        if other.status in ("optimal", "infeasible"):
            inscribed, circumscribed = (result, other) if _inscribed(sc) else (other, result)
            data["bracket"] = bracket_json(sc, inscribed, circumscribed)
        else:  # the time limit ran out in the second search: the file's own answer stands, unbracketed
            bracket_note = f"  bracket: none, the {_pyramid_name(_other_pyramid(sc))} pyramid's search stopped ({other.reason})"
    refined = None
    if args.refine and not stopped and not ctrl_c.hit:
        with _CtrlC() as ctrl_c:  # Ctrl-C stops the refinement within an evaluation: the grid optimum stands
            refined = _refine(sc, result, keep_going=lambda: not ctrl_c.hit)
    if refined is not None:
        data["refined"] = refined_json(sc, refined)
    write_json_atomic(folder.path / "result.json", data)
    # A stopped search has no base map and proves no grasp: result.json alone.
    figures = [] if args.no_figures or stopped or ctrl_c.hit else _draw(
        lambda figs: figs.write_all(loaded, result, folder.path, threads=opts["threads"], refined=refined), sc)
    if values is not None:  # before the commit: a full disk here leaves --out as it was
        write_values_csv(values, sc, result)
    folder.commit()
    path = folder.final / "result.json"
    figures = [folder.final / f.name for f in figures]

    q = args.quiet
    if stopped:
        best = "no grasp solved yet" if data["rho"] is None else f"best so far ρ = {data['rho']:.6f} {rho_unit(sc)}"
        bound = "none proven yet" if data["lower_bound"] is None else f"{data['lower_bound']:.6f} {rho_unit(sc)}"
        print(f"graspopt: {args.file}: stopped: {reason or result.reason}; {best}, lower bound {bound}; "
              f"wrote {path}", file=sys.stderr)
        return EXIT_INTERRUPTED if ctrl_c.hit else EXIT_STOPPED
    if ctrl_c.hit:  # the search had finished: its result is written, but the run was interrupted
        during = ("during the refinement (the proven grid optimum stands" if refined is not None
                  else "after the search (")
        print(f"graspopt: {args.file}: interrupted {during}; figures not drawn); wrote {path}", file=sys.stderr)
        return EXIT_INTERRUPTED
    if result.status == "optimal":
        ev = result.optimum
        kind = "enveloping grasp" if ev.enveloping else "fingertip grasp (one contact per finger)"
        _say(q, f"{sc.name}: ρ = {result.rho:.6f} {rho_unit(sc)}, optimum: candidate {result.optimum_index}, {kind}")
        _say_grasp(q, sc, ev, data["optimum"]["epsilon_quality"])
        for rank, (index, other) in enumerate(zip(result.top_index[1:], result.top[1:]), start=2):
            _say(q, f"  #{rank}: ρ = {other.rho:.6f} {rho_unit(sc)}, candidate {index}, {placement(sc, other.candidate)},"
                    f" points {' '.join(str(p) for p in other.candidate.points)}")
    else:
        _say(q, f"{sc.name}: infeasible: {result.reason or 'no candidate is feasible'}")
        if data["stats"]["feasible"] == 0:
            _say(q, f"  to see which step-1 rules reject the candidates, and where: graspopt diagnose {args.file}")
    if "bracket" in data:
        _say(q, bracket_line(sc, data["bracket"], args.file))
    elif bracket_note:
        _say(q, bracket_note)
    if refined is not None:
        _say(q, refined_line(sc, refined))
    ref_json, _ = ref
    if ref_json is not None:
        if ref_json["feasible"]:
            _say(q, f"  reference grasp: ρ = {ref_json['rho']:.6f} {rho_unit(sc)}")
        else:
            _say(q, f"  reference grasp: infeasible ({ref_json.get('reason', '')})")
    _say(q, _stats_line(data["stats"], searched if other is not None else None))
    _say(q, f"  wrote {path}" + (", " + ", ".join(str(f.name) for f in figures) if figures else ""))
    return EXIT_OK if result.status == "optimal" else EXIT_INFEASIBLE


def _bracket_interrupted(sc, result, data: dict) -> str:
    """result.json of a bracket whose second search Ctrl-C stopped (or kept from starting): "stopped", with what
    the first search proved, exactly (rho is its lower bound too) and as its side of the bracket."""
    other = _pyramid_name(_other_pyramid(sc))
    reason = (f"interrupted by Ctrl-C (SIGINT) during the bracket's second search ({other} pyramid): the "
              f"{'optimum' if result.status == 'optimal' else 'infeasibility'} under the file's "
              f"{_pyramid_name(sc.cones.approximation)} pyramid is proved, the bracket is not")
    data["status"], data["reason"], data["lower_bound"] = "stopped", reason, data["rho"]
    data["bracket"] = bracket_json(sc, *((result, None) if _inscribed(sc) else (None, result)))
    return reason


def _inscribed(sc) -> bool:
    return sc.cones.approximation == _core.ConeApproximation.INSCRIBED


def _other_pyramid(sc):
    """The pyramid the file did not choose: the bracket's other side."""
    return _core.ConeApproximation.CIRCUMSCRIBED if _inscribed(sc) else _core.ConeApproximation.INSCRIBED


def _pyramid_name(approximation) -> str:
    return approximation.name.lower()  # "inscribed", "circumscribed"


def bracket_line(sc, b: dict, file) -> str:
    """The bracket in words: ρ_in ≥ ρ_exact ≥ ρ_out, its width, which answer is the safe one."""
    unit, m = rho_unit(sc), b["sides"]
    if b["inscribed"] is None or b["circumscribed"] is None:
        side = "inscribed" if b["inscribed"] is None else "circumscribed"
        return f"  bracket ({m}-sided pyramids): no feasible grasp under the {side} pyramid, so no bracket"
    chosen = "inscribed" if _inscribed(sc) else "circumscribed"
    return (f"  bracket ({m}-sided pyramids): {b['inscribed']:.6f} ≥ ρ_exact ≥ {b['circumscribed']:.6f} {unit}, "
            f"width {b['width']:.3g}" + (f" ({100 * b['width'] / b['inscribed']:.2g} %)" if b["inscribed"] > 0 else "")
            + "; the optimum above is the "
            f"{chosen} one" + ("" if chosen == "inscribed" else " (the inscribed one is safe for the real cone)")
            + f"; more sides narrow it (solver.cone_sides in {Path(str(file)).name})")


def _refine(sc, result, keep_going=None):
    """The continuous refinement of an optimal result (None otherwise)."""
    return _core.refine(sc, result, keep_going=keep_going) if result.status == "optimal" else None


def refined_line(sc, refined) -> str:
    """One summary line: the refined ρ against the grid's, or why the grid optimum stands."""
    unit = rho_unit(sc)
    if not refined.refined:
        return f"  refined: none, the grid optimum stands ({refined.reason}; {refined.evaluations} evaluations)"
    d = point_dim(sc)
    tips = ", ".join(_fmt_vec(c.point[:d]) for c in refined.grasp.contacts)
    return (f"  refined: ρ = {refined.rho:.6f} {unit} (grid {refined.grid_rho:.6f}, −{refined.improvement:.3g}), "
            f"{placement(sc, refined.grasp)}, contacts {tips}; {refined.evaluations} evaluations, "
            f"{refined.stop_reason}, verified by step 1 and Subproblem 1")


def _say_grasp(quiet: bool, sc, ev, epsilon: Optional[float]) -> None:
    """The grasp in words, where its worst case is, and its Ferrari–Canny ε."""
    for line in describe_grasp(sc, ev) + _worst_lines(sc, ev):
        _say(quiet, line)
    if sc.space == _core.Space.SPATIAL:
        return  # no ε for a spatial grasp (result_json.epsilon_quality: the 6-D exact hull is too slow)
    eps = "not computed (too many primitive wrenches for the exact hull)" if epsilon is None else (
        f"{epsilon:.4g}" + (" (no force closure)" if epsilon == 0 else ""))
    _say(quiet, f"  Ferrari–Canny ε (L1, torques divided by the object's largest radius): {eps}; "
                "for reference, not what is optimised")


def _cmd_validate(args) -> int:
    loaded = _load(args.file)
    sc = loaded.scenario
    n, bases = sc.candidate_count, len(sc.search.bases)
    print(f"{args.file}: valid: {n:,} candidates ({bases:,} bases x {n // bases:,} point tuples), "
          f"{len(sc.hand.fingers)} fingers, {len(sc.object.candidates)} candidate points, {len(sc.poses)} poses"
          + (f", {len(sc.obstacles)} obstacles" if len(sc.obstacles) else ""))
    frame = object_frame_json(loaded)
    if frame is not None:
        print(f"  object frame Σ_O (the frame of every position in the file's other tables and in the results): the "
              f"object's centre of mass, at {_fmt_vec(frame['offset'])} in the frame its shape is given in")
    return EXIT_OK


def _cmd_evaluate(args) -> int:
    loaded = _load(args.file)
    sc = loaded.scenario
    n = len(sc.hand.fingers)
    if len(args.points) != n:
        raise _OptionError(f"--points: expected one candidate point index per finger ({n}), got {len(args.points)}")
    m = len(sc.object.candidates)
    for k in args.points:
        if k >= m:
            raise _OptionError(f"--points: expected indices below {m} (the object has {m} candidate points), got {k}")
    if len(set(args.points)) != len(args.points):
        raise _OptionError("--points: expected distinct candidate points (one per finger)")
    cand = _evaluated_candidate(sc, args)
    with (OutputFolder(args.out, into_existing=args.into_existing) if args.out else contextlib.nullcontext()) as folder:
        return _evaluate_into(args, loaded, cand, folder)


def _evaluate_into(args, loaded, cand, folder: Optional[OutputFolder]) -> int:
    sc = loaded.scenario
    t0 = time.perf_counter()
    ev = _core.evaluate(sc, cand)
    seconds = time.perf_counter() - t0
    data = evaluation_dict(sc, ev, source=str(args.file), seconds=seconds)
    q = args.quiet
    if data["status"] == "optimal":
        kind = "enveloping grasp" if ev.enveloping else "fingertip grasp"
        _say(q, f"{sc.name}: candidate feasible, φ = {ev.rho:.6f} {rho_unit(sc)} ({kind})")
        _say_grasp(q, sc, ev, data["optimum"]["epsilon_quality"])
    else:
        _say(q, f"{sc.name}: candidate infeasible: {data['reason']}")
    ref_json = data["reference"]
    if ref_json is not None:
        _say(q, f"  reference grasp: ρ = {ref_json['rho']:.6f} {rho_unit(sc)}" if ref_json["feasible"]
             else f"  reference grasp: infeasible ({ref_json.get('reason', '')})")
    if folder is not None:
        write_json_atomic(folder.path / "result.json", data)
        figures = [] if args.no_figures or not ev.feasible else _draw(
            lambda figs: figs.write_evaluation(loaded, ev, folder.path), sc)
        folder.commit()
        _say(q, f"  wrote {folder.final / 'result.json'}" + (", " + ", ".join(f.name for f in figures) if figures else ""))
    return EXIT_OK if data["status"] == "optimal" else EXIT_INFEASIBLE


def _evaluated_candidate(sc, args):
    """evaluate's candidate: --base X Y (planar) or X Y Z (spatial, palm unturned), or --palm K (spatial)."""
    spatial = sc.space == _core.Space.SPATIAL
    if args.palm is not None:
        if not spatial:
            raise _OptionError("--palm: a planar scenario has no palm placements; give --base X Y")
        bases = np.asarray(sc.search.bases)
        if args.palm >= len(bases):
            raise _OptionError(f"--palm: expected an index below {len(bases)} (the file's palm placements), "
                               f"got {args.palm}")
        return _core.Candidate(bases[args.palm], list(args.points), np.asarray(sc.search.palm(args.palm))[:3, :3])
    want = 3 if spatial else 2
    if len(args.base) != want:
        raise _OptionError(f"--base: expected {want} numbers ({'X Y Z' if spatial else 'X Y'}), got {len(args.base)}")
    return _core.Candidate(np.array(args.base, dtype=float), list(args.points))


def _where(pose: int) -> str:
    return "B_r" if pose < 0 else f"pose {pose}"


def diagnosis_lines(scenario, d: dict) -> list[str]:
    """graspopt.diagnose()'s counts in words: the tracks table by rule × finger, the poses where each
    rule bites most, the candidates by rule, and the examples."""
    names = [f.name or f"finger {i + 1}" for i, f in enumerate(scenario.hand.fingers)]
    points, poses = len(scenario.object.candidates), len(scenario.poses)
    blocked = d.get("bases_blocked", 0)
    clear = d["bases"] - d["bases_touching"] - blocked
    lines = [f"{scenario.name}: step 1 over {d['bases']} bases x {points} candidate points x {len(names)} fingers, "
             f"at B_r and {poses} poses",
             f"  bases: {d['bases']}, of which {d['bases_touching']} put the hand base on the object (base_object)"
             + (f" and {blocked} the palm on an obstacle (obstacle)" if blocked else ""),
             f"  finger tracks (one finger from one of the {clear} clear bases to one point), by first failing rule:"]
    width = max(12, *(len(n) for n in names))
    lines.append("    " + "rule".ljust(16) + "".join(n.rjust(width + 2) for n in names))
    for rule, per_finger in d["tracks"].items():
        totals = [sum(c) for c in per_finger]
        if rule != "none" and not any(totals):
            continue
        lines.append("    " + ("feasible" if rule == "none" else rule).ljust(16) + "".join(str(t).rjust(width + 2) for t in totals))
    for rule, per_finger in d["tracks"].items():
        if rule == "none":
            continue
        for name, counts in zip(names, per_finger):
            where = sorted(((c, p - 1) for p, c in enumerate(counts) if c), key=lambda x: (-x[0], x[1]))
            if where:
                shown = ", ".join(f"{_where(p)}: {c}" for c, p in where[:6])
                more = f", and {len(where) - 6} more poses" if len(where) > 6 else ""
                lines.append(f"    {rule}, {name}: first fails at {shown}{more}")
    if d["candidates"] is not None:
        total = sum(d["candidates"].values())
        parts = ", ".join(f"{'feasible' if r == 'none' else r} {n}" for r, n in d["candidates"].items() if n or r == "none")
        lines.append(f"  candidates ({total}) by first failing rule: {parts}")
    if d["examples"]:
        lines.append("  examples:")
    for x in d["examples"]:
        base = _fmt_vec(np.asarray(x["base"])[:point_dim(scenario)])
        if x["finger"] >= 0:
            text = (f"    {x['rule']}: {names[x['finger']]} from base {base} to point {x['points'][0]}, "
                    f"first at {_where(x['pose'])}")
        elif x["points"]:
            text = f"    {x['rule']}: base {base}, points {' '.join(str(p) for p in x['points'])}"
        else:
            text = f"    {x['rule']}: base {base}"
        lines.append(text + (f": {x['detail']}" if x["detail"] else ""))
    return lines


def _cmd_diagnose(args) -> int:
    loaded = _load(args.file)
    sc = loaded.scenario
    _check_size(sc, args)
    json_path = None if args.json is None else output_file(args.json, "--json", scenario=args.file)
    d = _core.diagnose(sc, examples=args.examples)
    for line in diagnosis_lines(sc, d):
        print(line)
    if json_path is not None:
        data = dict(d, scenario=str(args.file),
                    examples=[dict(x, base=[float(v) for v in x["base"]]) for x in d["examples"]])
        write_json_atomic(json_path, data)
        print(f"  wrote {args.json}")
    return EXIT_OK if d["candidates"]["none"] > 0 else EXIT_INFEASIBLE


def _draw(write, scenario) -> list:
    """write(the figures module) -> the paths it wrote: graspopt.figures for a planar scenario, graspopt.figures3d
    (grasp.html, grasp.png) for a spatial one; nothing, with a warning, without matplotlib (or plotly)."""
    try:  # matplotlib (and for 3-D plotly) only when drawing: optional dependencies (graspopt[figures])
        if scenario.space == _core.Space.SPATIAL:
            import plotly  # noqa: F401  (grasp.html)
            from . import figures3d as figs
        else:
            from . import figures as figs
    except ImportError as e:
        print(f"graspopt: warning: no figures ({e}); install matplotlib and plotly or pass --no-figures", file=sys.stderr)
        return []
    return write(figs)


class _OptionError(Exception):
    pass


class _Terminated(BaseException):
    """SIGTERM, raised where the run is so that its cleanup runs (--out's staging folder removed). A
    BaseException, as KeyboardInterrupt is, so that no `except Exception` swallows it."""


@contextlib.contextmanager
def _sigterm_raises():
    def handler(signum, frame):
        raise _Terminated
    try:
        previous = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread
        previous = None
    try:
        yield
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _run(args) -> int:
    if args.command == "solve":
        return _cmd_solve(args)
    if args.command == "diagnose":
        return _cmd_diagnose(args)
    if args.command == "validate":
        return _cmd_validate(args)
    return _cmd_evaluate(args)


class _Stdout:
    """sys.stdout during a run. Once its reader has gone (`graspopt diagnose FILE | head`), the rest of the text
    is dropped: the run still finishes its work (result.json, --json) and exits with its own status, with no
    message, where Python would end it with BrokenPipeError."""

    def __init__(self, stream):
        self.stream = stream
        self.reader_gone = False

    def write(self, text: str) -> int:
        if not self.reader_gone:
            try:
                return self.stream.write(text)
            except BrokenPipeError:
                self._drop()
        return len(text)

    def flush(self) -> None:
        if not self.reader_gone:
            try:
                self.stream.flush()
            except BrokenPipeError:
                self._drop()

    def _drop(self) -> None:
        self.reader_gone = True
        try:  # Python flushes the real stdout once more at exit: into /dev/null, not the closed pipe
            fd = self.stream.fileno()
        except (AttributeError, OSError, ValueError):
            return
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, fd)
        os.close(devnull)

    def __getattr__(self, name):  # isatty, fileno, encoding, …: the real stream's
        return getattr(self.stream, name)


def main(argv: Optional[Sequence[str]] = None) -> int:
    stdout = _Stdout(sys.stdout)
    sys.stdout = stdout
    try:
        return _main(argv)
    finally:
        stdout.flush()  # what is still buffered, while a closed pipe is still caught
        sys.stdout = stdout.stream


def _main(argv: Optional[Sequence[str]]) -> int:
    try:
        parser = make_parser()
        args = parser.parse_args(argv)
    except KeyboardInterrupt:
        print("graspopt: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    try:
        with _sigterm_raises():
            return _run(args)
    except _Terminated:
        print("graspopt: terminated (SIGTERM)", file=sys.stderr)
        return EXIT_TERMINATED
    except ScenarioError as e:
        print(f"graspopt: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (_OptionError, OutputError) as e:
        sys.stderr.write(_option_error(f"{parser.prog} {args.command}", str(e)))
        return EXIT_BAD_INPUT
    except ValueError as e:  # the core's own checks (e.g. evaluate's candidate)
        print(f"graspopt: error: {args.file}: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as e:  # writing the results failed after all (a full disk, a folder removed meanwhile)
        print(f"graspopt: error: cannot write {e.filename or 'the results'}: {e.strerror or e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("graspopt: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except RuntimeError as e:  # the core's own failure (a vertex LP's numerical_failure): a message, not a traceback
        print(f"graspopt: internal error: {args.file}: {e} (a defect of graspopt: please report it with the file)",
              file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
