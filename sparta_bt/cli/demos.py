"""``sparta-bt demos``: inspect, plot, import, generate and stress demonstrations."""

from __future__ import annotations

from pathlib import Path

from ..files import LocatedError, check_output
from ..registry import PluginError
from .args import (
    IMAGE,
    SEED,
    add_camera_options,
    console,
    debug,
    float_arg,
    group,
    int_arg,
    json_arg,
    out_path,
    progress,
    say,
    settings,
    write_json,
)


def cmd_demos_info(args) -> int:
    """A table per demonstration: objects, manipulators, frames, rate, duration, visibility, labels."""
    from rich.table import Table

    from ..demo import demo_files, load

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
    rows = []
    for f in files:
        d = load(f)
        rows.append(
            {
                "file": str(f),
                "objects": d.n_objects,
                "manipulators": list(d.manipulators),
                "frames": d.n_frames,
                "rate_hz": float(d.rate),
                "duration_s": float(d.duration),
                "visible_fraction": float(d.visible.mean()),
                "labels": len(d.events),
            }
        )
        table.add_row(
            f.name,
            str(d.n_objects),
            ", ".join(d.manipulators) or "-",
            str(d.n_frames),
            f"{d.rate:.1f}",
            f"{d.duration:.1f}",
            f"{d.visible.mean():.0%}",
            str(len(d.events)),
        )
    console().print(table)
    if args.json:
        write_json(args.json, {"demonstrations": rows})
    return 0


def cmd_demos_plot(args) -> int:
    """Draw one demonstration: per-object speed over time, visibility and labelled events."""
    from ..demo import load
    from ..plots import plot_demo

    demo = load(args.file)
    debug(f"{args.file}: {demo.n_objects} objects, {demo.n_frames} frames; speeds smoothed over {args.window:g} s")
    out = plot_demo(demo, args.output, window_s=args.window)
    print(f"wrote {out}")
    return 0


def cmd_demos_import(args) -> int:
    """Convert recordings of another format (BoxED) into demonstrations."""
    from ..importers import boxed

    if args.source != "boxed":
        raise PluginError(f"unknown demonstration source {args.source!r}; known: boxed")
    written = boxed.import_scenes(args.scenes, args.output, rate=args.rate, progress=lambda p: print(f"wrote {p}"))
    print(f"{len(written)} scene(s) converted into {args.output}")
    return 0


def cmd_demos_stress(args) -> int:
    """Write the stress demonstration sets (``--only`` some of them)."""
    from .. import stress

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
    """Record demonstrations of a task with the scripted physics demonstrator."""
    from ..sim.demonstrator import generate
    from ..task import load_task

    task = load_task(args.task)
    n = args.n if args.n is not None else task.demos["count"]
    seed = args.seed if args.seed is not None else task.demos["seed"]
    out = check_output(Path(args.output) if args.output else task.demo_dir, folder=True)
    with progress() as bar:
        job = bar.add_task(f"{task.name}: demonstrating", total=n)
        files = generate(task, n, seed, out, progress=lambda p: bar.advance(job, 1), force=args.force)
    print(f"wrote {len(files)} demonstrations (seeds {seed}..{seed + n - 1}) into {out}")
    return 0


def cmd_demos_play(args) -> int:
    """Play a demonstration back in PyBullet, its labelled and generated events shown as they happen."""
    from .. import learn
    from ..demo import load
    from ..sim.playback import Playback, task_beside
    from ..task import load_task

    demo = load(args.file)
    task_file = args.task or task_beside(args.file)
    task = load_task(task_file) if task_file else None
    debug(f"shapes from {task_file}" if task_file else "no task file: objects drawn as boxes")
    generated = ()
    if args.learner != "none":
        learner = learn.create(args.learner, **settings(args.set))
        if hasattr(learner, "segmentation"):
            generated = tuple(learner.segmentation(demo).events)
        else:
            raise PluginError(f"learner {args.learner!r} does not expose its segmentation (use --learner none)")
    playback = Playback(demo, task, generated, gui=args.output is None)
    try:
        if args.output is None:
            playback.play_window(speed=args.speed)
            say(f"played {args.file} ({demo.duration:.1f} s at {args.speed:g}x)")
            return 0
        from ..sim.video import Video

        camera = playback.camera(args.width, args.height).with_(
            azimuth=args.azimuth, elevation=args.elevation, distance=args.distance
        )
        video = Video(args.output, fps=args.fps)
        times = playback.times(args.fps, args.speed)
        with progress() as bar:
            job = bar.add_task("frames", total=len(times))
            for t in times:
                video.add(playback.frame(float(t), camera, labels=not args.no_labels))
                bar.advance(job)
        out = video.close()
        if video.note:
            say(f"note: {video.note}")
        print(f"wrote {out}: {video.frames} frames at {args.fps:g} fps ({demo.duration:.1f} s at {args.speed:g}x)")
        return 0
    finally:
        playback.close()


def add_commands(sub) -> None:
    """Add this module's commands to the ``sparta-bt`` subparsers ``sub``."""
    dsub = group(sub, "demos", "inspect, plot and import demonstrations")
    info = dsub.add_parser("info", help="a table of demonstrations: objects, frames, rate, visibility")
    info.add_argument("paths", nargs="+", metavar="FILE|DIR")
    json_arg(info)
    info.set_defaults(func=cmd_demos_info)
    plot = dsub.add_parser("plot", help="per-object speed over time, visibility and labels, as an image")
    plot.add_argument("file", metavar="FILE")
    plot.add_argument("-o", "--output", required=True, metavar="OUT.png", type=out_path(*IMAGE))
    plot.add_argument(
        "--window",
        type=float_arg(0.0, 60.0),
        default=0.5,
        metavar="S",
        help="smooth the speeds over a centred window of S seconds (default 0.5; 0: frame to frame)",
    )
    plot.set_defaults(func=cmd_demos_plot)
    play = dsub.add_parser(
        "play", help="watch a demonstration in PyBullet, its labelled and generated events as they happen"
    )
    play.add_argument("file", metavar="DEMO")
    play.add_argument(
        "-o", "--output", metavar="OUT.mp4", type=out_path(".mp4", ".gif"), help="write a video (default: a window)"
    )
    play.add_argument("--task", metavar="TASK.yaml", help="object shapes from this task (default: the one beside it)")
    play.add_argument(
        "--learner", default="sparta", help="whose segmentation gives the generated events ('none': labels only)"
    )
    play.add_argument("--set", action="append", default=[], metavar="PARAM=VALUE", help="a learner hyperparameter")
    play.add_argument("--fps", type=float_arg(1.0, 60.0), default=10.0, help="video frames per second (default 10)")
    play.add_argument(
        "--speed", type=float_arg(0.05, 100.0), default=1.0, help="times the recording's pace (default 1)"
    )
    play.add_argument("--width", type=int_arg(16, 4096), default=640, help="video pixels (default 640)")
    play.add_argument("--height", type=int_arg(16, 4096), default=480, help="video pixels (default 480)")
    add_camera_options(play)
    play.set_defaults(func=cmd_demos_play)
    imp = dsub.add_parser("import", help="convert recordings of another format into demonstrations")
    imp.add_argument("source", choices=["boxed"], help="the recording format")
    imp.add_argument("scenes", nargs="+", metavar="SCENE_DIR")
    imp.add_argument("-o", "--output", required=True, metavar="OUT_DIR", type=out_path(folder=True))
    imp.add_argument(
        "--rate",
        type=float_arg(0.0, 10000.0, low_open=True),
        default=20.0,
        help="frame rate of the output grid in Hz (default 20)",
    )
    imp.set_defaults(func=cmd_demos_import)

    gen = dsub.add_parser("generate", help="record demonstrations of a task with the scripted demonstrator")
    gen.add_argument("task", metavar="TASK.yaml")
    gen.add_argument("-n", type=int_arg(1, 10000), default=None, help="how many (default: the task's demos.count)")
    gen.add_argument("--seed", type=SEED, default=None, help="first seed (default: the task's demos.seed)")
    gen.add_argument(
        "-o", "--output", default=None, metavar="DIR", type=out_path(folder=True), help="default: the task's demos.dir"
    )
    gen.add_argument(
        "--force",
        action="store_true",
        help="replace the demonstrations already in the folder (default: refuse to mix them)",
    )
    gen.set_defaults(func=cmd_demos_generate)

    st = dsub.add_parser(
        "stress",
        help="write the stress demonstration sets (two hands at once, glitches, "
        "handovers, interleaved steps, renamed objects, a failed recording)",
    )
    st.add_argument(
        "-o",
        "--output",
        default="tasks/stress",
        metavar="DIR",
        type=out_path(folder=True),
        help="default: tasks/stress",
    )
    st.add_argument(
        "--seed",
        type=int_arg(0, 2**32 - 1000),
        default=7000,
        help="base seed; scenario i uses seed + 100 i (default 7000)",
    )
    st.add_argument("-n", type=int_arg(1, 1000), default=8, help="demonstrations per scenario (default 8)")
    st.add_argument(
        "--only",
        action="append",
        default=None,
        metavar="NAME",
        help="only this scenario (repeatable): two_hands, glitchy, handover, interleaved, renamed, one_failed",
    )
    st.set_defaults(func=cmd_demos_stress)
