"""The ``sparta-bt`` command: parse arguments, call the library, print results.

Every subcommand is a small function ``cmd_*``; errors a user can act on (a bad file, an
unknown plugin) are printed as one ``error:`` line with the location, and exit with status 2.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import __version__
from .demo import DemoFormatError
from .registry import PluginError
from .robot.model import RobotConfigError
from .skeleton import SkeletonFormatError
from .task import TaskError

USER_ERRORS: tuple[type[Exception], ...] = (DemoFormatError, PluginError, SkeletonFormatError, TaskError,
                                            RobotConfigError, FileNotFoundError)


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
    """DemoSets from demonstration folders or files (task files join them once tasks exist)."""
    from .demo import load_any
    from .evaluate import DemoSet

    sets = []
    for p in map(Path, paths):
        if p.suffix in (".yaml", ".yml"):
            from .task import load_task

            task = load_task(p)
            sets.append(DemoSet(task.name, task.load_demos(), task.reference, dict(task.learner_params)))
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
                raise DemoFormatError(p, None, None, "no demonstrations (*.csv or *.npz) in this folder")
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


def cmd_demos_generate(args) -> int:
    from .sim.demonstrator import generate
    from .task import load_task

    task = load_task(args.task)
    n = args.n if args.n is not None else task.demos["count"]
    seed = args.seed if args.seed is not None else task.demos["seed"]
    out = Path(args.output) if args.output else task.demo_dir
    with _progress() as bar:
        job = bar.add_task(f"{task.name}: demonstrating", total=n)
        files = generate(task, n, seed, out, progress=lambda p: bar.advance(job, 1))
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

    from . import learners

    table = Table(title="installed learners")
    for col in ("learner", "hyperparameter", "default"):
        table.add_column(col)
    for name in learners.available():
        for k, (hp, default) in enumerate(learners.hyperparameters(name).items()):
            table.add_row(name if k == 0 else "", hp, repr(default))
    _console().print(table)
    return 0


def cmd_learn(args) -> int:
    from . import learners

    (dset,) = _demo_sets([args.source])
    params = {**dset.learner_params, **_settings(args.set)}
    learner = learners.create(args.learner or "sparta", **params)
    with _progress() as bar:
        task = bar.add_task(f"segmenting {len(dset.demos)} demonstrations", total=len(dset.demos))
        skeleton = learner.fit(dset.demos, progress=lambda k: bar.advance(task, k))
    skeleton.save(args.output)
    for i, step in enumerate(skeleton.steps, 1):
        print(f"  {i}. {step.describe()}  (seen in {step.support}/{skeleton.n_demos})")
    print(f"wrote {args.output}: {len(skeleton.steps)} steps")
    return 0


def cmd_segment(args) -> int:
    from . import learners
    from .demo import load
    from .plots import plot_segmentation

    learner = learners.create(args.learner, **_settings(args.set))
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
    return 0


# ---- eval --------------------------------------------------------------------------------

def cmd_eval(args) -> int:
    import json

    from rich.table import Table

    from . import learners
    from .evaluate import model_rows, plot, segmentation_rows, summary

    sets = _demo_sets(args.sources)
    names = [n.strip() for n in args.learner.split(",") if n.strip()]
    rows, models = [], []
    for dset in sets:
        for name in names:
            params = {**dset.learner_params, **_settings(args.set)} if name == "sparta" else _settings(args.set)
            rows += segmentation_rows(dset, name, learners.create(name, **params))
            if dset.reference is not None or args.models:
                with _progress() as bar:
                    sizes = [n for n in range(2, 9) if n <= len(dset.demos)]
                    task = bar.add_task(f"{dset.name} / {name}: fitting subsets", total=len(sizes) * args.repeats)
                    models.append(model_rows(dset, name, params, sizes=sizes, repeats=args.repeats,
                                             progress=lambda k: bar.advance(task, k)))
    summ = summary(rows)
    sa = {(m["task"], m["learner"]): m["structural_accuracy_by_n"] for m in models}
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
    if models and any(m["heldout_loglik_by_n"] for m in models):
        mt = Table(title="held-out log-likelihood by number of training demonstrations")
        for col in ("task", "learner", "n: mean log-likelihood of the held-out demonstrations"):
            mt.add_column(col)
        for m in models:
            mt.add_row(m["task"], m["learner"],
                       "  ".join(f"{n}: {v:.1f}" for n, v in m["heldout_loglik_by_n"].items()) or "-")
        con.print(mt)
    if args.json:
        Path(args.json).write_text(json.dumps({"demos": rows, "summary": summ, "tasks": models}, indent=2))
        print(f"wrote {args.json}")
    if args.plot:
        print(f"wrote {plot(summ, models, args.plot)}")
    return 0


# ---- run ---------------------------------------------------------------------------------

def cmd_run(args) -> int:
    print("sparta-bt run is not available yet: the behaviour-tree executive and the PR2 "
          "simulation are not implemented in this version. Nothing was run.", file=sys.stderr)
    return 3


# ---- bench -------------------------------------------------------------------------------

def cmd_bench(args) -> int:
    from . import bench

    return bench.main(args)


# ---- parser ------------------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="sparta-bt", description=(
        "Learn what a demonstrated manipulation task achieves and run it as a behaviour tree."))
    p.add_argument("--version", action="version", version=f"sparta-bt {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    demos = sub.add_parser("demos", help="inspect, plot and import demonstrations")
    dsub = demos.add_subparsers(dest="demos_command", metavar="SUBCOMMAND")
    dsub.required = True
    info = dsub.add_parser("info", help="a table of demonstrations: objects, frames, rate, visibility")
    info.add_argument("paths", nargs="+", metavar="FILE|DIR")
    info.set_defaults(func=cmd_demos_info)
    plot = dsub.add_parser("plot", help="per-object speed over time, visibility and labels, as an image")
    plot.add_argument("file", metavar="FILE")
    plot.add_argument("-o", "--output", required=True, metavar="OUT.png")
    plot.set_defaults(func=cmd_demos_plot)
    imp = dsub.add_parser("import", help="convert recordings of another format into demonstrations")
    imp.add_argument("source", choices=["boxed"], help="the recording format")
    imp.add_argument("scenes", nargs="+", metavar="SCENE_DIR")
    imp.add_argument("-o", "--output", required=True, metavar="OUT_DIR")
    imp.add_argument("--rate", type=float, default=20.0, help="frame rate of the output grid in Hz (default 20)")
    imp.set_defaults(func=cmd_demos_import)

    lp = sub.add_parser("learners", help="the installed learner plugins and their hyperparameters")
    lp.set_defaults(func=cmd_learners)

    learn = sub.add_parser("learn", help="learn a task skeleton from demonstrations")
    learn.add_argument("source", metavar="TASK.yaml|DEMO_DIR")
    learn.add_argument("-o", "--output", required=True, metavar="skeleton.yaml")
    learn.add_argument("--learner", default=None, help="learner plugin (default: the task's, else sparta)")
    learn.add_argument("--set", action="append", metavar="KEY=VALUE", help="a hyperparameter (repeatable)")
    learn.set_defaults(func=cmd_learn)

    seg = sub.add_parser("segment", help="segment one demonstration and draw MI, edges, rest and events")
    seg.add_argument("file", metavar="DEMO")
    seg.add_argument("-o", "--output", required=True, metavar="seg.png")
    seg.add_argument("--learner", default="sparta")
    seg.add_argument("--set", action="append", metavar="KEY=VALUE", help="a hyperparameter (repeatable)")
    seg.set_defaults(func=cmd_segment)

    skel = sub.add_parser("skeleton", help="inspect task skeletons")
    ssub = skel.add_subparsers(dest="skeleton_command", metavar="SUBCOMMAND")
    ssub.required = True
    show = ssub.add_parser("show", help="steps, reference objects, goal means and spreads")
    show.add_argument("file", metavar="skeleton.yaml")
    show.set_defaults(func=cmd_skeleton_show)

    ev = sub.add_parser("eval", help="EDS / SD on labelled demonstrations; structural accuracy on tasks")
    ev.add_argument("sources", nargs="+", metavar="DIR_OR_TASK")
    ev.add_argument("--learner", default="sparta", help="comma-separated learner plugins (default: sparta)")
    ev.add_argument("--set", action="append", metavar="KEY=VALUE", help="a hyperparameter (repeatable)")
    ev.add_argument("--json", metavar="FILE", help="also write machine-readable results")
    ev.add_argument("--plot", metavar="FILE.png", help="also draw the results")
    ev.add_argument("--models", action="store_true",
                    help="also fit models on training subsets for sets without a reference (held-out likelihood)")
    ev.add_argument("--repeats", type=int, default=10, help="random training subsets per size (default 10)")
    ev.set_defaults(func=cmd_eval)

    gen = dsub.add_parser("generate", help="record demonstrations of a task with the scripted demonstrator")
    gen.add_argument("task", metavar="TASK.yaml")
    gen.add_argument("-n", type=int, default=None, help="how many (default: the task's demos.count)")
    gen.add_argument("--seed", type=int, default=None, help="first seed (default: the task's demos.seed)")
    gen.add_argument("-o", "--output", default=None, metavar="DIR", help="default: the task's demos.dir")
    gen.set_defaults(func=cmd_demos_generate)

    sim = sub.add_parser("sim", help="the PyBullet world of a task")
    simsub = sim.add_subparsers(dest="sim_command", metavar="SUBCOMMAND")
    simsub.required = True
    sshow = simsub.add_parser("show", help="render the initial scene with the robot (TinyRenderer)")
    sshow.add_argument("task", metavar="TASK.yaml")
    sshow.add_argument("-o", "--output", required=True, metavar="scene.png")
    sshow.add_argument("--width", type=int, default=800)
    sshow.add_argument("--height", type=int, default=600)
    sshow.set_defaults(func=cmd_sim_show)

    run = sub.add_parser("run", help="learn a task and execute it on the PR2 (not available yet)")
    run.add_argument("task", metavar="TASK.yaml")
    run.add_argument("--sim", action="store_true", help="run in the PyBullet simulation")
    run.set_defaults(func=cmd_run)

    bench = sub.add_parser("bench", help="benchmarks that print their figures")
    bench.add_argument("name", choices=["demo-io", "learn", "robot", "control"], help="what to measure")
    bench.add_argument("--small", action="store_true", help="a small size (as CI runs it)")
    bench.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    bench.set_defaults(func=cmd_bench)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except USER_ERRORS as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
