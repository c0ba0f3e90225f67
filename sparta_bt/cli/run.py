"""``sparta-bt run`` and ``eval-run``: execute a task once, or on many seeds, and say what was achieved."""

from __future__ import annotations

import sys
from pathlib import Path

from ..files import atomic_write
from . import args as _args
from .args import SEED, bridge_port, console, float_arg, int_arg, out_path, parallel_args, progress, say


def cmd_run(args) -> int:
    """Run a task once, in simulation or through a bridge; say predicate by predicate what was achieved."""
    from ..run import run_task
    from ..skeleton import TaskSkeleton
    from ..task import load_task

    if not args.sim and not args.bridge:
        print(
            "error: say where to run: --sim (PyBullet) or --bridge tcp://HOST:PORT (a robot-side server)",
            file=sys.stderr,
        )
        return 2
    if args.bridge and (args.gui or args.gui_hold or args.record):
        print("error: --gui, --gui-hold and --record show the simulation: use them with --sim", file=sys.stderr)
        return 2
    task = load_task(args.task)
    skeleton = TaskSkeleton.load(args.skeleton) if args.skeleton else None
    backend = None
    if args.bridge:
        from ..bridge.client import BridgeBackend, parse_endpoint
        from ..run import learn_task

        parse_endpoint(args.bridge)  # a malformed address is refused before learning
        if skeleton is None and args.tree is None:  # learn first: a session idle while learning would lapse
            say(f"learning {task.name} from {task.demo_dir} ...")
            skeleton = learn_task(task)
        backend = BridgeBackend(args.bridge, keys=args.keys, takeover=args.takeover)
    from rich.markup import escape  # names and reasons are the user's text, not markup

    out = Path(args.output) if args.output else Path("runs") / task.name
    con = console()
    state = {"last": -1.0}

    def show(t, tip):
        if t - state["last"] >= 1.0 and _args.VERBOSITY >= 0:
            state["last"] = t
            node = tip.name.rsplit(".", 1)[-1] if tip is not None else "-"
            msg = tip.feedback_message if tip is not None and tip.feedback_message else ""
            con.print(f"[dim]t={t:6.1f} s[/dim]  {escape(node)}  [dim]{escape(msg.rsplit(': ', 1)[-1][:60])}[/dim]")

    if skeleton is None and args.tree is None:
        say(f"learning {task.name} from {task.demo_dir} ...")
    report = run_task(
        task,
        seed=args.seed,
        skeleton=skeleton,
        tree_file=args.tree,
        out_dir=out,
        gui=args.gui or args.gui_hold,
        gui_hold=args.gui_hold,
        record_dir=args.record,
        on_tick=show,
        backend=backend,
        resume_wait=args.resume_wait,
        groot2=args.groot2,
        monitor=(lambda url: con.print(f"monitor: {url}")) if args.monitor == 0 else args.monitor,
    )
    for pred, ok in report.predicates.items():
        con.print(f"  {'[green]✓[/green]' if ok else '[red]✕[/red]'} {escape(pred)}")
    for st in report.steps:
        con.print(f"  {escape(st['name'])}: {st['status']} in {st['duration_s']:.1f} s {escape(st['reason'])}")
    verdict = (
        "[green]task achieved[/green]" if report.success else f"[red]task not achieved[/red] {escape(report.reason)}"
    )
    for note in report.notes:
        con.print(f"[yellow]note:[/yellow] {escape(note)}")
    if report.video:
        con.print(escape(f"recorded {report.video} (and the last frame, {Path(report.video).parent / 'last.png'})"))
    con.print(f"{verdict}  (sim {report.sim_time_s:.1f} s, wall {report.wall_time_s:.1f} s); wrote {escape(str(out))}/")
    return 0 if report.success else 1


def _resumed_episodes(path: Path, task: str, seeds: list[int], tree: str | None) -> dict[int, dict]:
    """The episodes of the sweep in ``path`` that ``--resume`` keeps (all but those that ended in an error), by
    seed; a file that is not this sweep's (another task, another ``--tree``: ``tree`` is its SHA-256), or whose
    episodes it would drop, is refused (it is left as it is)."""
    import json

    from ..files import LocatedError, read_text

    try:
        old = json.loads(read_text(path, "sweep file"))
        episodes = old["episodes"]
        by_seed = {int(e["seed"]): e for e in episodes}
        if not isinstance(old["task"], str) or not all(isinstance(e, dict) and "tree_status" in e for e in episodes):
            raise TypeError
    except (ValueError, KeyError, TypeError, AttributeError, RecursionError):
        raise LocatedError(
            path, None, "--resume: expected the JSON an eval-run --json writes ({task, seeds, episodes})"
        ) from None
    if old["task"] != task:
        raise LocatedError(
            path,
            None,
            f"--resume: this file holds a sweep of task {old['task']!r}, not {task!r}; give another --json file",
        )
    if old.get("tree_sha256", tree) != tree:  # (a file written before it was recorded cannot tell)
        raise LocatedError(
            path,
            None,
            "--resume: this file's episodes ran another tree than --tree gives now; give another --json file",
        )
    dropped = sorted(set(by_seed) - set(seeds))
    if dropped:
        raise LocatedError(
            path,
            None,
            f"--resume: this file holds episodes of seeds {dropped[0]}..{dropped[-1]} outside this sweep's "
            f"{seeds[0]}..{seeds[-1]} (resuming would drop them); give the same --first-seed and --episodes, or another file",
        )
    return {k: e for k, e in by_seed.items() if e["tree_status"] != "error"}


def cmd_eval_run(args) -> int:
    """Run a task on ``--episodes`` seeds from ``--first-seed`` and report the success rate (and the failures)."""
    import hashlib
    import json

    from ..run import learn_task, run_episodes
    from ..skeleton import TaskSkeleton
    from ..task import load_task
    from ..tree import xml as tree_xml

    if args.resume and not args.json:
        print("error: --resume continues the sweep written to --json FILE; give the file", file=sys.stderr)
        return 2
    task = load_task(args.task)
    if args.tree:
        tree_xml.load(args.tree, {o.name for o in task.objects})  # a bad tree is refused before any episode
    seeds = [args.first_seed + k for k in range(args.episodes)]
    episodes: dict[int, dict] = {}
    tree = hashlib.sha256(Path(args.tree).read_bytes()).hexdigest() if args.tree else None
    if args.resume and Path(args.json).exists():  # refused before anything is learned or run
        episodes = _resumed_episodes(Path(args.json), task.name, seeds, tree)
    skeleton = TaskSkeleton.load(args.skeleton) if args.skeleton else None
    if skeleton is None and not args.tree:
        skeleton = learn_task(task)

    def write() -> None:
        done = [episodes[s] for s in seeds if s in episodes]
        rate = sum(e["success"] for e in done) / len(done) if done else 0.0
        body = {"task": task.name, "seeds": [seeds[0], seeds[-1]], "success_rate": rate, "tree_sha256": tree}
        body["episodes"] = done
        atomic_write(args.json, json.dumps(body, indent=2))

    todo = [s for s in seeds if s not in episodes]
    with progress() as bar:
        job = bar.add_task(f"{task.name}: episodes", total=len(seeds), completed=len(seeds) - len(todo))

        def finished(report) -> None:
            episodes[report.seed] = report.to_dict()
            bar.advance(job, 1)
            if args.json:
                write()  # as each finishes: an interrupted sweep resumes from here

        run_episodes(
            task,
            todo,
            args.runs,
            skeleton=skeleton,
            tree_file=args.tree,
            on_done=finished,
            workers=args.workers,
            scheduler=args.scheduler,
        )
    done = [episodes[s] for s in seeds]
    achieved = sum(e["success"] for e in done)
    rate = achieved / len(done)
    print(f"{task.name}: {achieved}/{len(done)} episodes achieved ({rate:.0%}); seeds {seeds[0]}..{seeds[-1]}")
    for e in done:
        if not e["success"]:
            print(f"  seed {e['seed']}: {e['reason']}")
    if args.json:
        write()
        print(f"wrote {args.json}")
    if args.min_success is not None and rate < args.min_success:
        print(f"below --min-success {args.min_success:g}", file=sys.stderr)
        return 1
    return 0


def add_commands(sub) -> None:
    """Add this module's commands to the ``sparta-bt`` subparsers ``sub``."""
    run = sub.add_parser("run", help="learn a task, compile its tree and execute it on the PR2")
    run.add_argument("task", metavar="TASK.yaml")
    run.add_argument("--sim", action="store_true", help="run in the PyBullet simulation")
    run.add_argument("--gui", action="store_true", help="show the simulation in PyBullet's window, at real time")
    run.add_argument("--gui-hold", action="store_true", help="--gui, and keep the window open after the run")
    run.add_argument("--seed", type=SEED, default=0, help="randomises the initial scene (default 0)")
    run.add_argument("--tree", metavar="FILE", help="run this (edited) tree instead of compiling one")
    run.add_argument("--skeleton", metavar="FILE", help="use this skeleton instead of learning one")
    run.add_argument(
        "--record",
        metavar="DIR",
        type=out_path(folder=True),
        help="film the simulated run: DIR/run.mp4 (a GIF without an MP4 encoder), time and active node on it",
    )
    run.add_argument("-o", "--output", metavar="DIR", type=out_path(folder=True), help="default: runs/TASK")
    run.add_argument("--bridge", metavar="tcp://HOST:PORT", help="run through a robot-side bridge server")
    run.add_argument("--keys", metavar="DIR", help="CURVE keys (sparta-bt bridge keygen) for the bridge")
    run.add_argument(
        "--resume-wait",
        type=float_arg(0.0, 3600.0),
        default=0.0,
        metavar="S",
        help="when the bridge is lost, wait this long for it to come back (default: halt)",
    )
    run.add_argument(
        "--takeover",
        action="store_true",
        help="take the robot from another client that holds it (the robot first stops)",
    )
    run.add_argument(
        "--groot2",
        nargs="?",
        const=1667,
        type=bridge_port,
        metavar="PORT",
        help="let Groot2 watch the tree live on 127.0.0.1:PORT and PORT+1 (default 1667)",
    )
    run.add_argument(
        "--monitor",
        nargs="?",
        const=0,
        type=int_arg(0, 65535),
        metavar="PORT",
        help="watch the tree live in a browser: a page on 127.0.0.1:PORT (a free port if none)",
    )
    run.set_defaults(func=cmd_run)

    er = sub.add_parser("eval-run", help="run a task on randomised scenes and report the success rate")
    er.add_argument("task", metavar="TASK.yaml")
    er.add_argument("--episodes", type=int_arg(1, 100000), default=20)
    er.add_argument(
        "--first-seed", type=int_arg(0, 2**31), default=100, help="seeds other than the demonstrations' (default 100..)"
    )
    er.add_argument("--runs", default="runs", type=out_path(folder=True), help="where each episode's run folder goes")
    er.add_argument("--json", metavar="FILE", type=out_path(".json"), help="the episodes' reports, as they finish")
    er.add_argument("--tree", metavar="FILE", help="run this (edited) tree on every seed instead of compiling one")
    er.add_argument("--skeleton", metavar="FILE", help="use this skeleton instead of learning one")
    parallel_args(er, "episodes")
    er.add_argument(
        "--min-success", type=float_arg(0.0, 1.0), default=None, help="exit with 1 below this success rate (0..1)"
    )
    er.set_defaults(func=cmd_eval_run)
