"""The ``sparta-bt`` command: parse arguments, call the library, print results.

Every subcommand is a small function ``cmd_*``; errors a user can act on (a bad file, an
unknown plugin) are printed as one ``error:`` line with the location, and exit with status 2.
"""
from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path

from . import __version__
from .files import LocatedError, atomic_write, check_output, read_text
from .registry import PluginError
from .robot.model import RobotConfigError
from .tree.compile import CompileError
from .bridge.client import BridgeError

USER_ERRORS: tuple[type[Exception], ...] = (LocatedError, PluginError, RobotConfigError, CompileError, BridgeError)


def _progress():
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                    console=_console(), transient=False)


def _settings(pairs) -> dict:
    """``--set key=value`` pairs, values parsed as YAML scalars (``0.2``, ``true``, ``A``)."""
    import yaml

    out = {}
    for item in pairs or []:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise PluginError(f"--set {item!r}: expected KEY=VALUE, e.g. --set alpha_MI=0.2")
        out[key.strip()] = yaml.safe_load(value)
    return out


def _demo_sets(paths):
    """DemoSets from task files (with their reference skeletons), demonstration folders or files."""
    from .demo import load_any
    from .evaluate import DemoSet

    sets = []
    for p in map(Path, paths):
        if p.suffix in (".yaml", ".yml"):
            from .task import load_any_task

            task = load_any_task(p)
            sets.append(DemoSet(task.name, task.load_demos(), task.reference, dict(task.learner_params),
                                dict(getattr(task, "features", {}) or {}), task.learner,
                                list(getattr(task, "corrupted", []) or [])))
        else:
            sets.append(DemoSet(p.stem if p.is_file() else p.name, load_any(p)))
    return sets


def _console():
    from rich.console import Console

    console = Console()
    return console if console.is_terminal else Console(width=160)


# ---- demos -------------------------------------------------------------------------------

def cmd_demos_info(args) -> int:
    from rich.table import Table

    from .demo import demo_files, load

    files: list[Path] = []
    for p in map(Path, args.paths):
        if p.is_dir():
            found = demo_files(p)
            if not found:
                raise LocatedError(p, None, "no demonstrations (*.csv or *.npz) in this folder")
            files += found
        else:
            files.append(p)
    table = Table(title="demonstrations")
    for col in ("file", "objects", "manipulators", "frames", "rate Hz", "duration s", "visible", "labels"):
        table.add_column(col, justify="left" if col in ("file", "manipulators") else "right")
    for f in files:
        d = load(f)
        table.add_row(f.name, str(d.n_objects), ", ".join(d.manipulators) or "-", str(d.n_frames),
                      f"{d.rate:.1f}", f"{d.duration:.1f}", f"{d.visible.mean():.0%}", str(len(d.events)))
    _console().print(table)
    return 0


def cmd_demos_plot(args) -> int:
    from .demo import load
    from .plots import plot_demo

    out = plot_demo(load(args.file), args.output)
    print(f"wrote {out}")
    return 0


def cmd_demos_import(args) -> int:
    from .importers import boxed

    if args.source != "boxed":
        raise PluginError(f"unknown demonstration source {args.source!r}; known: boxed")
    written = boxed.import_scenes(args.scenes, args.output, rate=args.rate,
                                  progress=lambda p: print(f"wrote {p}"))
    print(f"{len(written)} scene(s) converted into {args.output}")
    return 0


def _int_arg(lo: int, hi: int):
    """An argparse type: a whole number in ``lo..hi``."""
    def parse(text: str) -> int:
        import re

        if not re.fullmatch(r"[+-]?[0-9]{1,20}", text):
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text[:40]!r}")
        v = int(text)
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"expected a whole number in {lo}..{hi}, got {v}")
        return v
    return parse


def _float_arg(lo: float, hi: float, low_open: bool = False):
    """An argparse type: a finite number in ``lo..hi`` (above ``lo`` with ``low_open``)."""
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text[:40]!r}") from None
        if not (lo < v <= hi if low_open else lo <= v <= hi):      # also refuses NaN
            raise argparse.ArgumentTypeError(f"expected a number {'>' if low_open else '>='} {lo:g} and <= {hi:g}, "
                                             f"got {text[:40]}")
        return v
    return parse


def _out(*suffixes: str, folder: bool = False):
    """An argparse type: a path to write (a file with one of ``suffixes``, or a folder), checked now."""
    def parse(text: str) -> str:
        if not text:
            raise argparse.ArgumentTypeError("expected a path")
        if suffixes and Path(text).suffix.lower() not in suffixes:
            raise argparse.ArgumentTypeError(f"{text[:80]}: expected a file name ending {' or '.join(suffixes)}")
        try:
            check_output(text, folder=folder)
        except LocatedError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        return text
    return parse


SEED = _int_arg(0, 2**32 - 1)
IMAGE = (".png", ".svg", ".pdf", ".jpg")


def cmd_demos_stress(args) -> int:
    from . import stress

    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise PluginError(f"{out}: expected a folder for the stress sets, found a file")
    unknown = [n for n in (args.only or ()) if n not in stress.SCENARIOS]
    if unknown:
        raise PluginError(f"--only {unknown[0]!r}: no such stress scenario (known: {', '.join(stress.SCENARIOS)})")
    for path in stress.write_all(out, args.seed, args.n, args.only):
        print(f"wrote {path}")
    return 0


def cmd_demos_generate(args) -> int:
    from .sim.demonstrator import generate
    from .task import load_task

    task = load_task(args.task)
    n = args.n if args.n is not None else task.demos["count"]
    seed = args.seed if args.seed is not None else task.demos["seed"]
    out = check_output(Path(args.output) if args.output else task.demo_dir, folder=True)
    with _progress() as bar:
        job = bar.add_task(f"{task.name}: demonstrating", total=n)
        files = generate(task, n, seed, out, progress=lambda p: bar.advance(job, 1), force=args.force)
    print(f"wrote {len(files)} demonstrations (seeds {seed}..{seed + n - 1}) into {out}")
    return 0


def cmd_sim_show(args) -> int:
    from .sim.world import World
    from .task import load_task

    task = load_task(args.task)
    with World(task) as world:
        world.settle(0.3)
        out = world.save_image(args.output, width=args.width, height=args.height)
    print(f"wrote {out}")
    return 0


# ---- learners, learn, segment, skeleton ---------------------------------------------------

def cmd_learners(args) -> int:
    from rich.table import Table

    from . import learn

    table = Table(title="installed learners")
    for col in ("learner", "hyperparameter", "default"):
        table.add_column(col)
    for name in learn.available():
        for k, (hp, default) in enumerate(learn.hyperparameters(name).items()):
            table.add_row(name if k == 0 else "", hp, repr(default))
    _console().print(table)
    return 0


def cmd_learn(args) -> int:
    from . import learn

    default, defaults = "sparta", {}
    if Path(args.source).suffix in (".yaml", ".yml"):
        from .task import load_any_task

        t = load_any_task(args.source)
        default, defaults = t.learner, t.learner_params
    name = args.learner or default
    params = {**(defaults if name == default else {}), **_settings(args.set)}
    learner = learn.create(name, **params)            # refused before any demonstration is read
    (dset,) = _demo_sets([args.source])
    with _progress() as bar:
        task = bar.add_task(f"segmenting {len(dset.demos)} demonstrations", total=len(dset.demos))
        skeleton = learner.fit(dset.demos, progress=lambda k: bar.advance(task, k))
    skeleton.save(args.output)
    grouped = {k: gi for gi, g in enumerate(skeleton.unordered) for c in g for k in c}
    for i, step in enumerate(skeleton.steps, 1):
        mark = f"  [any order, group {grouped[i - 1] + 1}]" if i - 1 in grouped else ""
        print(f"  {i}. {step.describe()}  (seen in {step.support}/{skeleton.n_demos}){mark}")
    for a in skeleton.report.get("set_aside", ()):
        print(f"  set aside {a['demo']}: {a['reason']}")
    print(f"wrote {args.output}: {len(skeleton.steps)} steps from {skeleton.n_demos} demonstrations")
    return 0


def cmd_segment(args) -> int:
    from . import learn
    from .demo import load
    from .plots import plot_segmentation

    learner = learn.create(args.learner, **_settings(args.set))
    if not hasattr(learner, "segmentation"):
        raise PluginError(f"learner {args.learner!r} does not expose its segmentation for plotting")
    demo = load(args.file)
    seg = learner.segmentation(demo)
    for e in seg.events:
        print(f"  {e}")
    out = plot_segmentation(seg, args.output)
    print(f"wrote {out}: {len(seg.events)} events, {len(seg.edges)} edges")
    return 0


def cmd_skeleton_show(args) -> int:
    import numpy as np
    from rich.table import Table
    from scipy.spatial.transform import Rotation

    from .skeleton import TaskSkeleton

    sk = TaskSkeleton.load(args.file)
    con = _console()
    con.print(f"[bold]{args.file}[/bold]: learner {sk.learner or '?'}, {sk.n_demos} demonstrations, "
              f"{len(sk.steps)} steps; objects: " + ", ".join(f"{o.name} ({o.role})" for o in sk.objects))
    table = Table()
    for col in ("step", "what", "seen", "reference", "mean xyz [m]", "mean rpy [deg]", "spread xyz [mm]", "spread rot [deg]"):
        table.add_column(col)
    for i, s in enumerate(sk.steps, 1):
        first = True
        for g in s.goals or [None]:
            row = [str(i), s.describe().split(" relative")[0], f"{s.support}/{sk.n_demos}"] if first else ["", "", ""]
            first = False
            if g is None:
                table.add_row(*row, "-", "", "", "", "")
                continue
            rpy = Rotation.from_rotvec(g.mean[3:]).as_euler("xyz", degrees=True)
            sd = np.sqrt(np.diag(g.cov))
            table.add_row(*row, g.reference, " ".join(f"{v:+.3f}" for v in g.mean[:3]),
                          " ".join(f"{v:+.0f}" for v in rpy), " ".join(f"{v * 1e3:.1f}" for v in sd[:3]),
                          " ".join(f"{np.degrees(v):.1f}" for v in sd[3:]))
    con.print(table)
    for gi, g in enumerate(sk.unordered, 1):
        chains = " | ".join(", ".join(str(k + 1) for k in c) for c in g)
        con.print(f"unordered group {gi}: chains of steps {chains} may run in any order")
    for a in sk.report.get("set_aside", ()):
        con.print(f"set aside when learning: {a['demo']}: {a['reason']}")
    return 0


# ---- eval --------------------------------------------------------------------------------

def cmd_eval(args) -> int:
    import json

    from rich.table import Table

    from . import learn
    from .evaluate import model_rows, plot, segmentation_rows, summary

    sets = _demo_sets(args.sources)
    names = [n.strip() for n in args.learner.split(",") if n.strip()]
    rows, models = [], []
    for dset in sets:
        for name in names:
            params = {**dset.learner_params, **_settings(args.set)} if name == dset.learner else _settings(args.set)
            rows += segmentation_rows(dset, name, learn.create(name, **params))
            if dset.reference is not None or args.models:
                with _progress() as bar:
                    sizes = [n for n in range(2, 9) if n <= len(dset.demos)]
                    task = bar.add_task(f"{dset.name} / {name}: fitting subsets", total=len(sizes) * args.repeats)
                    models.append(model_rows(dset, name, params, sizes=sizes, repeats=args.repeats,
                                             progress=lambda k: bar.advance(task, k)))
    summ = summary(rows)
    sa = {(m["task"], m["learner"]): m["structural_accuracy_by_n"] for m in models}
    po = {(m["task"], m["learner"]): m.get("partial_order_by_n", {}) for m in models}
    aside = {(m["task"], m["learner"]): m.get("set_aside_by_n", {}) for m in models}
    table = Table(title="EDS: labelled events found in order; SD: (generated - labelled) / labelled; "
                        "SA: structural accuracy by number of training demonstrations")
    for col in ("set", "learner", "demos", "EDS", "SD", "SA (n: value)"):
        table.add_column(col)
    for r in summ:
        by_n = sa.get((r["set"], r["learner"]), {})
        table.add_row(r["set"], r["learner"], str(r["demos"]), f"{r['eds']:.2f}", f"{r['sd']:+.2f}",
                      "  ".join(f"{n}: {v:.2f}" for n, v in by_n.items()) or "-")
    con = _console()
    con.print(table)
    extra = [(k, po[k], aside[k]) for k in po if po[k] or any(aside[k].values())]
    if extra:
        xt = Table(title="partial order recovered (every order the reference admits) and demonstrations set aside, "
                         "by number of training demonstrations")
        for col in ("set", "learner", "partial order (n: value)", "set aside per fit (n: mean)"):
            xt.add_column(col)
        for (sname, lname), p_, a_ in extra:
            xt.add_row(sname, lname, "  ".join(f"{n}: {v:.2f}" for n, v in p_.items()) or "-",
                       "  ".join(f"{n}: {v:.1f}" for n, v in a_.items()))
        con.print(xt)
    marked = [r for r in rows if r.get("corrupted")]
    for r in marked:
        con.print(f"left out of the means (marked corrupted in its set file): {r['file']} "
                  f"({r['learner']}: EDS {r['eds']}, {r['events_generated']} events for {r['events_labelled']} labels)")
    if models and any(m["heldout_loglik_by_n"] for m in models):
        mt = Table(title="held-out log-likelihood by number of training demonstrations")
        for col in ("task", "learner", "n: mean log-likelihood of the held-out demonstrations"):
            mt.add_column(col)
        for m in models:
            mt.add_row(m["task"], m["learner"],
                       "  ".join(f"{n}: {v:.1f}" for n, v in m["heldout_loglik_by_n"].items()) or "-")
        con.print(mt)
    if args.json:
        atomic_write(args.json, json.dumps({"demos": rows, "summary": summ, "tasks": models}, indent=2))
        print(f"wrote {args.json}")
    if args.plot:
        print(f"wrote {plot(summ, models, args.plot)}")
    return 0


# ---- run ---------------------------------------------------------------------------------

def cmd_run(args) -> int:
    from .executive import run_task
    from .skeleton import TaskSkeleton
    from .task import load_task

    if not args.sim and not args.bridge:
        print("error: say where to run: --sim (PyBullet) or --bridge tcp://HOST:PORT (a robot-side server)",
              file=sys.stderr)
        return 2
    task = load_task(args.task)
    skeleton = TaskSkeleton.load(args.skeleton) if args.skeleton else None
    backend = None
    if args.bridge:
        from .bridge.client import BridgeBackend, parse_endpoint
        from .executive import learn_task

        parse_endpoint(args.bridge)                        # a malformed address is refused before learning
        if skeleton is None and args.tree is None:      # learn first: a session idle while learning would lapse
            con = _console()
            con.print(f"learning {task.name} from {task.demo_dir} ...")
            skeleton = learn_task(task)
        backend = BridgeBackend(args.bridge, keys=args.keys, takeover=args.takeover)
    out = Path(args.output) if args.output else Path("runs") / task.name
    con = _console()
    state = {"last": -1.0}

    def show(t, tip):
        if t - state["last"] >= 1.0:
            state["last"] = t
            node = tip.name.rsplit(".", 1)[-1] if tip is not None else "-"
            msg = tip.feedback_message if tip is not None and tip.feedback_message else ""
            con.print(f"[dim]t={t:6.1f} s[/dim]  {node}  [dim]{msg.rsplit(': ', 1)[-1][:60]}[/dim]")

    if skeleton is None and args.tree is None:
        con.print(f"learning {task.name} from {task.demo_dir} ...")
    report = run_task(task, seed=args.seed, skeleton=skeleton, tree_file=args.tree, out_dir=out, gui=args.gui,
                      record_dir=args.record, on_tick=show, backend=backend, resume_wait=args.resume_wait)
    for pred, ok in report["predicates"].items():
        con.print(f"  {'[green]✓[/green]' if ok else '[red]✕[/red]'} {pred}")
    for st in report["steps"]:
        con.print(f"  {st['name']}: {st['status']} in {st['duration_s']:.1f} s {st['reason']}")
    verdict = "[green]task achieved[/green]" if report["success"] else f"[red]task not achieved[/red] {report['reason']}"
    con.print(f"{verdict}  (sim {report['sim_time_s']:.1f} s, wall {report['wall_time_s']:.1f} s); wrote {out}/")
    return 0 if report["success"] else 1


def _bridge_port(text: str) -> int:
    """``--port``: the first of the bridge's three ports."""
    import re

    from .bridge.protocol import check_port

    if not re.fullmatch(r"[0-9]{1,5}", text):
        raise argparse.ArgumentTypeError(f"expected a port number (digits), got {text[:40]!r}")
    try:
        return check_port(int(text))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("port: ")) from None


def cmd_bridge_serve(args) -> int:
    import numpy as np

    from .bridge.server import RobotServer, SimAdapter

    if args.sim:
        from .robot import load_robot
        from .sim.backend import SimBackend
        from .sim.demonstrator import sample_layout
        from .sim.world import World
        from .task import load_task

        task = load_task(args.sim)
        robot = load_robot(task.robot_config)
        world = World(task, robot=robot, initial_poses=sample_layout(task, np.random.default_rng(args.seed)))
        world.settle(0.3)
        adapter = SimAdapter(SimBackend(world), robot)
    elif args.ros:
        from .bridge.ros import RosAdapter
        from .robot import load_robot

        try:
            adapter = RosAdapter(load_robot("pr2"))
        except ImportError as exc:
            print(f"error: --ros needs ROS 1 with rospy and the PR2 messages on this machine ({exc})", file=sys.stderr)
            return 2
    else:
        print("error: serve what? --sim TASK.yaml or --ros", file=sys.stderr)
        return 2
    import zmq

    try:
        server = RobotServer(adapter, host=args.host, port=args.port, keys=args.keys, watchdog=args.watchdog,
                             lease=args.lease)
    except (zmq.ZMQError, OSError) as exc:
        print(f"error: cannot serve on {args.host}:{args.port}..{args.port + 2}: {exc}", file=sys.stderr)
        return 2
    print(f"serving on tcp://{args.host}:{args.port} (commands {args.port + 1}, requests {args.port + 2})", flush=True)
    server.serve()
    return 0


def cmd_bridge_keygen(args) -> int:
    from .bridge.keys import keygen

    out = keygen(args.folder)
    print(f"wrote {out['server']} (robot side), {out['client']} (executive) and {args.folder}/clients/client.key")
    return 0


def cmd_eval_run(args) -> int:
    import json

    from .executive import learn_task, run_task
    from .task import load_task

    task = load_task(args.task)
    skeleton = learn_task(task)
    seeds = [args.first_seed + k for k in range(args.episodes)]
    results = []
    with _progress() as bar:
        job = bar.add_task(f"{task.name}: episodes", total=len(seeds))
        for s in seeds:
            r = run_task(task, seed=s, skeleton=skeleton, out_dir=Path(args.runs) / f"{task.name}_{s}")
            results.append(r)
            bar.advance(job, 1)
    rate = sum(r["success"] for r in results) / len(results)
    print(f"{task.name}: {sum(r['success'] for r in results)}/{len(results)} episodes achieved ({rate:.0%}); "
          f"seeds {seeds[0]}..{seeds[-1]}")
    if args.json:
        atomic_write(args.json, json.dumps({"task": task.name, "success_rate": rate, "episodes": results}, indent=2))
        print(f"wrote {args.json}")
    return 0


def cmd_tree_show(args) -> int:
    import py_trees

    from .tree import xml as tree_xml

    root = tree_xml.load(args.file)
    print(py_trees.display.unicode_tree(root))
    return 0


def cmd_tree_render(args) -> int:
    import shutil

    import py_trees

    from .tree import xml as tree_xml

    root = tree_xml.load(args.file)
    dot = py_trees.display.dot_tree(root)
    out = Path(args.output)
    dot_path = out.with_suffix(".dot")
    atomic_write(dot_path, dot.to_string())
    if shutil.which("dot") is None:
        print(f"Graphviz 'dot' is not installed, so no {out.suffix[1:] or 'image'} was drawn; wrote {dot_path} "
              f"(render it with: dot -T{out.suffix[1:] or 'svg'} {dot_path} -o {out})")
        return 0
    fmt = out.suffix[1:] or "svg"
    atomic_write(out, dot.create(format=fmt))
    print(f"wrote {out} and {dot_path}")
    return 0


def cmd_trace_show(args) -> int:
    import json

    from rich.table import Table

    table = Table(title=str(args.file))
    for col in ("t [s]", "node", "status", "message"):
        table.add_column(col)
    colours = {"RUNNING": "yellow", "SUCCESS": "green", "FAILURE": "red", "INVALID": "dim"}
    path = Path(args.file)
    for k, line in enumerate(read_text(path, "trace file").splitlines(), 1):
        if not line.strip():
            continue
        try:
            r = json.loads(line)
            if "event" in r and "node" not in r:       # a halt or a resume of the run
                r = {"t": r["t"], "node": "(run)", "status": str(r["event"]).upper(), "message": r.get("message")}
            t, node, status = float(r["t"]), str(r["node"]), str(r["status"])
        except (ValueError, KeyError, TypeError, AttributeError, RecursionError):
            raise LocatedError(path, k, "expected a JSON object with t, node, status") from None
        if status == "INVALID" and not args.all:
            continue
        msg = (r.get("message") or "").rsplit(": ", 1)[-1]
        table.add_row(f"{t:.2f}", node, f"[{colours.get(status, '')}]{status}[/]", msg[:70])
    _console().print(table)
    return 0


def check_file(path) -> str:
    """What a user file is, after reading it as sparta-bt would (a :class:`LocatedError` if it is not usable)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if path.is_dir():
        from .demo import load_dir

        demos = load_dir(path)
        return f"folder of {len(demos)} demonstrations"
    if suffix in (".csv", ".npz"):
        from .demo import load

        d = load(path)
        return f"demonstration: {d.n_objects} objects, {d.n_frames} frames, {len(d.events)} labels"
    if suffix == ".xml":
        from .tree import xml as tree_xml

        root = tree_xml.load(path)
        return f"tree: {sum(1 for _ in root.iterate())} nodes"
    if suffix in (".yaml", ".yml"):
        from .files import load_yaml

        raw = load_yaml(path, "YAML file")
        if isinstance(raw, dict) and "format_version" in raw:
            from .skeleton import TaskSkeleton

            sk = TaskSkeleton.load(path)
            return f"skeleton: {len(sk.steps)} steps, {len(sk.objects)} objects"
        from .task import load_any_task

        t = load_any_task(path)
        if hasattr(t, "objects"):
            return f"task {t.name!r}: {len(t.objects)} objects, {len(t.success)} success predicates"
        return f"demonstration set {t.name!r}"
    raise LocatedError(path, None, "expected a task, set or skeleton (.yaml), a tree (.xml) or a demonstration "
                                   "(.csv, .npz, or a folder of them)")


def cmd_check(args) -> int:
    bad = 0
    for f in args.files:
        try:
            print(f"ok     {f}: {check_file(f)}")
        except USER_ERRORS as exc:
            bad += 1
            print(f"error: {exc}", file=sys.stderr)
    return 2 if bad else 0


# ---- bench -------------------------------------------------------------------------------

def cmd_bench(args) -> int:
    from . import bench

    return bench.main(args)


# ---- parser ------------------------------------------------------------------------------

def _group(sub, name: str, help: str):
    """A command whose subcommands are required (``sparta-bt demos info``, ``sparta-bt tree show``...)."""
    group = sub.add_parser(name, help=help).add_subparsers(dest=f"{name}_command", metavar="SUBCOMMAND")
    group.required = True
    return group


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="sparta-bt", description=(
        "Learn what a demonstrated manipulation task achieves and run it as a behaviour tree."))
    p.add_argument("--version", action="version", version=f"sparta-bt {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    dsub = _group(sub, "demos", "inspect, plot and import demonstrations")
    info = dsub.add_parser("info", help="a table of demonstrations: objects, frames, rate, visibility")
    info.add_argument("paths", nargs="+", metavar="FILE|DIR")
    info.set_defaults(func=cmd_demos_info)
    plot = dsub.add_parser("plot", help="per-object speed over time, visibility and labels, as an image")
    plot.add_argument("file", metavar="FILE")
    plot.add_argument("-o", "--output", required=True, metavar="OUT.png", type=_out(*IMAGE))
    plot.set_defaults(func=cmd_demos_plot)
    imp = dsub.add_parser("import", help="convert recordings of another format into demonstrations")
    imp.add_argument("source", choices=["boxed"], help="the recording format")
    imp.add_argument("scenes", nargs="+", metavar="SCENE_DIR")
    imp.add_argument("-o", "--output", required=True, metavar="OUT_DIR", type=_out(folder=True))
    imp.add_argument("--rate", type=_float_arg(0.0, 10000.0, low_open=True), default=20.0,
                     help="frame rate of the output grid in Hz (default 20)")
    imp.set_defaults(func=cmd_demos_import)

    lp = sub.add_parser("learners", help="the installed learner plugins and their hyperparameters")
    lp.set_defaults(func=cmd_learners)

    learn = sub.add_parser("learn", help="learn a task skeleton from demonstrations")
    learn.add_argument("source", metavar="TASK.yaml|DEMO_DIR")
    learn.add_argument("-o", "--output", required=True, metavar="skeleton.yaml", type=_out(".yaml", ".yml"))
    learn.add_argument("--learner", default=None, help="learner plugin (default: the task's, else sparta)")
    learn.add_argument("--set", action="append", metavar="KEY=VALUE", help="a hyperparameter (repeatable)")
    learn.set_defaults(func=cmd_learn)

    seg = sub.add_parser("segment", help="segment one demonstration and draw MI, edges, rest and events")
    seg.add_argument("file", metavar="DEMO")
    seg.add_argument("-o", "--output", required=True, metavar="seg.png", type=_out(*IMAGE))
    seg.add_argument("--learner", default="sparta")
    seg.add_argument("--set", action="append", metavar="KEY=VALUE", help="a hyperparameter (repeatable)")
    seg.set_defaults(func=cmd_segment)

    ssub = _group(sub, "skeleton", "inspect task skeletons")
    show = ssub.add_parser("show", help="steps, reference objects, goal means and spreads")
    show.add_argument("file", metavar="skeleton.yaml")
    show.set_defaults(func=cmd_skeleton_show)

    ev = sub.add_parser("eval", help="EDS / SD on labelled demonstrations; structural accuracy on tasks")
    ev.add_argument("sources", nargs="+", metavar="DIR_OR_TASK")
    ev.add_argument("--learner", default="sparta", help="comma-separated learner plugins (default: sparta)")
    ev.add_argument("--set", action="append", metavar="KEY=VALUE", help="a hyperparameter (repeatable)")
    ev.add_argument("--json", metavar="FILE", type=_out(".json"), help="also write machine-readable results")
    ev.add_argument("--plot", metavar="FILE.png", type=_out(*IMAGE), help="also draw the results")
    ev.add_argument("--models", action="store_true",
                    help="also fit models on training subsets for sets without a reference (held-out likelihood)")
    ev.add_argument("--repeats", type=_int_arg(1, 100000), default=10,
                    help="random training subsets per size (default 10)")
    ev.set_defaults(func=cmd_eval)

    gen = dsub.add_parser("generate", help="record demonstrations of a task with the scripted demonstrator")
    gen.add_argument("task", metavar="TASK.yaml")
    gen.add_argument("-n", type=_int_arg(1, 10000), default=None, help="how many (default: the task's demos.count)")
    gen.add_argument("--seed", type=SEED, default=None, help="first seed (default: the task's demos.seed)")
    gen.add_argument("-o", "--output", default=None, metavar="DIR", type=_out(folder=True),
                     help="default: the task's demos.dir")
    gen.add_argument("--force", action="store_true",
                     help="replace the demonstrations already in the folder (default: refuse to mix them)")
    gen.set_defaults(func=cmd_demos_generate)

    st = dsub.add_parser("stress", help="write the stress demonstration sets (two hands at once, glitches, "
                                        "handovers, interleaved steps, renamed objects, a failed recording)")
    st.add_argument("-o", "--output", default="tasks/stress", metavar="DIR", type=_out(folder=True),
                    help="default: tasks/stress")
    st.add_argument("--seed", type=_int_arg(0, 2**32 - 1000), default=7000, help="base seed; scenario i uses seed + 100 i (default 7000)")
    st.add_argument("-n", type=_int_arg(1, 1000), default=8, help="demonstrations per scenario (default 8)")
    st.add_argument("--only", action="append", default=None, metavar="NAME",
                    help="only this scenario (repeatable): two_hands, glitchy, handover, interleaved, renamed, one_failed")
    st.set_defaults(func=cmd_demos_stress)

    simsub = _group(sub, "sim", "the PyBullet world of a task")
    sshow = simsub.add_parser("show", help="render the initial scene with the robot (TinyRenderer)")
    sshow.add_argument("task", metavar="TASK.yaml")
    sshow.add_argument("-o", "--output", required=True, metavar="scene.png", type=_out(".png", ".jpg"))
    sshow.add_argument("--width", type=_int_arg(16, 8192), default=800, help="pixels (16..8192, default 800)")
    sshow.add_argument("--height", type=_int_arg(16, 8192), default=600, help="pixels (16..8192, default 600)")
    sshow.set_defaults(func=cmd_sim_show)

    run = sub.add_parser("run", help="learn a task, compile its tree and execute it on the PR2")
    run.add_argument("task", metavar="TASK.yaml")
    run.add_argument("--sim", action="store_true", help="run in the PyBullet simulation")
    run.add_argument("--gui", action="store_true", help="show the PyBullet window")
    run.add_argument("--seed", type=SEED, default=0, help="randomises the initial scene (default 0)")
    run.add_argument("--tree", metavar="FILE", help="run this (edited) tree instead of compiling one")
    run.add_argument("--skeleton", metavar="FILE", help="use this skeleton instead of learning one")
    run.add_argument("--record", metavar="DIR", type=_out(folder=True), help="save 10 frames per simulated second here")
    run.add_argument("-o", "--output", metavar="DIR", type=_out(folder=True), help="default: runs/TASK")
    run.add_argument("--bridge", metavar="tcp://HOST:PORT", help="run through a robot-side bridge server")
    run.add_argument("--keys", metavar="DIR", help="CURVE keys (sparta-bt bridge keygen) for the bridge")
    run.add_argument("--resume-wait", type=_float_arg(0.0, 3600.0), default=0.0, metavar="S",
                     help="when the bridge is lost, wait this long for it to come back (default: halt)")
    run.add_argument("--takeover", action="store_true",
                     help="take the robot from another client that holds it (the robot first stops)")
    run.set_defaults(func=cmd_run)

    bsub = _group(sub, "bridge", "the ZeroMQ bridge to a robot")
    serve = bsub.add_parser("serve", help="the robot side: serve a simulated PR2 (--sim TASK.yaml) or the real one (--ros)")
    serve.add_argument("--sim", metavar="TASK.yaml", help="a PyBullet world of this task")
    serve.add_argument("--ros", action="store_true", help="the PR2 through ROS (rospy)")
    serve.add_argument("--seed", type=SEED, default=0)
    serve.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    serve.add_argument("--port", type=_bridge_port, default=5555, help="state port (1..65533); commands +1, requests +2")
    serve.add_argument("--keys", metavar="DIR", help="serve with CURVE; accept the public keys in DIR/clients")
    serve.add_argument("--watchdog", type=_float_arg(0.0, 10.0, low_open=True), default=0.1,
                       help="seconds without a command before the arms stop")
    serve.add_argument("--lease", type=_float_arg(0.0, 3600.0, low_open=True), default=1.0,
                       help="seconds of silence after which the owning client loses the robot (default 1)")
    serve.set_defaults(func=cmd_bridge_serve)
    kg = bsub.add_parser("keygen", help="make CURVE keys for a server and a client")
    kg.add_argument("folder", metavar="DIR", type=_out(folder=True))
    kg.set_defaults(func=cmd_bridge_keygen)

    er = sub.add_parser("eval-run", help="run a task on randomised scenes and report the success rate")
    er.add_argument("task", metavar="TASK.yaml")
    er.add_argument("--episodes", type=_int_arg(1, 100000), default=20)
    er.add_argument("--first-seed", type=_int_arg(0, 2**31), default=100,
                    help="seeds other than the demonstrations' (default 100..)")
    er.add_argument("--runs", default="runs", type=_out(folder=True), help="where each episode's run folder goes")
    er.add_argument("--json", metavar="FILE", type=_out(".json"))
    er.set_defaults(func=cmd_eval_run)

    tsub = _group(sub, "tree", "inspect behaviour-tree files")
    tshow = tsub.add_parser("show", help="the tree as unicode")
    tshow.add_argument("file", metavar="tree.xml")
    tshow.set_defaults(func=cmd_tree_show)
    trender = tsub.add_parser("render", help="draw the tree (Graphviz if installed, else the .dot file)")
    trender.add_argument("file", metavar="tree.xml")
    trender.add_argument("-o", "--output", required=True, metavar="tree.svg", type=_out(".svg", ".png", ".pdf", ".dot"))
    trender.set_defaults(func=cmd_tree_render)

    trsub = _group(sub, "trace", "inspect run traces")
    trshow = trsub.add_parser("show", help="a timeline of node statuses")
    trshow.add_argument("file", metavar="trace.jsonl")
    trshow.add_argument("--all", action="store_true", help="also show INVALID (reset) entries")
    trshow.set_defaults(func=cmd_trace_show)

    chk = sub.add_parser("check", help="read files as sparta-bt would and say what is wrong with each, by line")
    chk.add_argument("files", nargs="+", metavar="FILE",
                     help="task / set / skeleton YAML, tree XML, demonstration CSV / NPZ or a folder of them")
    chk.set_defaults(func=cmd_check)

    bench = sub.add_parser("bench", help="benchmarks that print their figures")
    bench.add_argument("name", choices=["demo-io", "learn", "robot", "control", "bridge"], help="what to measure")
    bench.add_argument("--small", action="store_true", help="a small size (as CI runs it)")
    bench.add_argument("--json", metavar="FILE", type=_out(".json"), help="also write the figures as JSON")
    bench.set_defaults(func=cmd_bench)
    return p


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv=None) -> int:
    import threading

    if threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:
        signal.signal(signal.SIGTERM, _interrupt)     # a terminated run still writes its report
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except USER_ERRORS as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:          # a path the user gave that cannot be read or written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
