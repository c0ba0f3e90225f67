"""``sparta-bt learners``, ``learn``, ``segment``, ``skeleton show`` and ``eval``: the learner side."""

from __future__ import annotations

import sys
from pathlib import Path

from ..files import atomic_write
from ..registry import PluginError
from .args import (
    IMAGE,
    console,
    debug,
    group,
    int_arg,
    json_arg,
    out_path,
    parallel_args,
    progress,
    settings,
    write_json,
)


def demo_sets(paths):
    """DemoSets from task files (with their reference skeletons), demonstration folders or files."""
    from ..demo import load_any
    from ..evaluate import DemoSet

    sets = []
    for p in map(Path, paths):
        debug(f"reading {p}")
        if p.suffix in (".yaml", ".yml"):
            from ..task import load_any_task

            task = load_any_task(p)
            sets.append(
                DemoSet(
                    task.name,
                    task.load_demos(),
                    task.reference,
                    dict(task.learner_params),
                    dict(getattr(task, "features", {}) or {}),
                    task.learner,
                    list(getattr(task, "corrupted", []) or []),
                )
            )
        else:
            sets.append(DemoSet(p.stem if p.is_file() else p.name, load_any(p)))
    return sets


def cmd_learners(args) -> int:
    """List the installed learner plugins with their hyperparameters and defaults."""
    from rich.table import Table

    from .. import learn

    table = Table(title="installed learners")
    for col in ("learner", "hyperparameter", "default", "unit", "meaning"):
        table.add_column(col)
    out: dict = {}
    for name in learn.available():
        docs = getattr(learn.learner_class(name), "PARAM_DOCS", {})
        out[name] = {}
        for k, (hp, default) in enumerate(learn.hyperparameters(name).items()):
            meaning, unit = docs.get(hp, ("", ""))
            out[name][hp] = {"default": default, "unit": unit, "meaning": meaning}
            shown = "none" if default is None else str(default).lower() if isinstance(default, bool) else str(default)
            table.add_row(name if k == 0 else "", hp, shown, unit, meaning)
    console().print(table)
    if args.json:
        write_json(args.json, {"learners": out})
    return 0


def cmd_learn(args) -> int:
    """Learn a task skeleton and write it; say which demonstrations were set aside and why."""
    from .. import learn

    default, defaults = "sparta", {}
    if Path(args.source).suffix in (".yaml", ".yml"):
        from ..task import load_any_task

        t = load_any_task(args.source)
        default, defaults = t.learner, t.learner_params
    name = args.learner or default
    params = {**(defaults if name == default else {}), **settings(args.set)}
    learner = learn.create(name, **params)  # refused before any demonstration is read
    debug(f"learner {name}: {learner.get_params()}")
    (dset,) = demo_sets([args.source])
    with progress() as bar:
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
    """Segment one demonstration; list its events beside the labels, as EDS pairs them; draw MI, edges,
    resting spans and both kinds of event."""
    from .. import learn, metrics
    from ..demo import load
    from ..plots import plot_segmentation

    learner = learn.create(args.learner, **settings(args.set))
    if not hasattr(learner, "segmentation"):
        raise PluginError(f"learner {args.learner!r} does not expose its segmentation for plotting")
    debug(f"learner {args.learner}: {learner.get_params()}")
    demo = load(args.file)
    seg = learner.segmentation(demo)
    labelled = list(demo.events)
    pairing = metrics.event_matching(labelled, seg.events)
    paired = {j: i for i, j in enumerate(pairing) if j is not None}
    for j, e in enumerate(seg.events):
        note = "" if not labelled else f"  = label {paired[j] + 1}" if j in paired else "  (no label: extra)"
        print(f"  {e}{note}")
    for i, e in enumerate(labelled):
        if pairing[i] is None:
            print(f"  missed label {i + 1}: {e}")
    if labelled:
        print(f"EDS {metrics.eds(labelled, seg.events)}, SD {metrics.sd(labelled, seg.events):+.2f}")
    out = plot_segmentation(seg, args.output)
    print(f"wrote {out}: {len(seg.events)} events, {len(seg.edges)} edges")
    if args.json:
        write_json(
            args.json,
            {
                "file": str(args.file),
                "learner": args.learner,
                "labelled": [e.to_dict() for e in labelled],
                "generated": [e.to_dict() for e in seg.events],
                "pairing": pairing,
                "eds": metrics.eds(labelled, seg.events) if labelled else None,
                "sd": metrics.sd(labelled, seg.events) if labelled else None,
            },
        )
    return 0


def cmd_skeleton_show(args) -> int:
    """A skeleton's steps, reference objects, goal means and spreads, as a table."""
    import numpy as np
    from rich import box
    from rich.markup import escape
    from rich.table import Table
    from scipy.spatial.transform import Rotation

    from ..skeleton import TaskSkeleton

    sk = TaskSkeleton.load(args.file)
    con = console()
    con.print(
        f"[bold]{args.file}[/bold]: learner {sk.learner or '?'}, {sk.n_demos} demonstrations, "
        f"{len(sk.steps)} steps; objects: " + ", ".join(f"{o.name} ({o.role})" for o in sk.objects)
    )
    table = Table(box=box.SIMPLE_HEAD, pad_edge=False)
    for col in (
        "step",
        "what",
        "seen",
        "reference",
        "mean xyz [m]",
        "mean rpy [deg]",
        "spread xyz [mm]",
        "spread rot [deg]",
    ):
        table.add_column(escape(col), justify="left" if col in ("what", "reference") else "right")
    rows: list[dict] = []
    for i, s in enumerate(sk.steps, 1):
        goals: list[dict] = []
        rows.append({"step": i, "what": s.describe(), "seen": s.support, "of": sk.n_demos, "goals": goals})
        first = True
        for g in s.goals or [None]:
            row = [str(i), s.describe().split(" relative")[0], f"{s.support}/{sk.n_demos}"] if first else ["", "", ""]
            first = False
            if g is None:
                table.add_row(*row, "-", "", "", "", "")
                continue
            rpy = Rotation.from_rotvec(g.mean[3:]).as_euler("xyz", degrees=True)
            sd = np.sqrt(np.diag(g.cov))
            goals.append(
                {
                    "reference": g.reference,
                    "mean_xyz_m": [float(v) for v in g.mean[:3]],
                    "mean_rpy_deg": [float(v) for v in rpy],
                    "spread_xyz_m": [float(v) for v in sd[:3]],
                    "spread_rot_deg": [float(np.degrees(v)) for v in sd[3:]],
                }
            )
            table.add_row(
                *row,
                g.reference,
                " ".join(f"{v:+.3f}" for v in g.mean[:3]),
                " ".join(f"{v:+.0f}" for v in rpy),
                " ".join(f"{v * 1e3:.0f}" for v in sd[:3]),
                " ".join(f"{np.degrees(v):.1f}" for v in sd[3:]),
            )
    con.print(table)
    if args.json:
        write_json(args.json, {"file": str(args.file), "learner": sk.learner, "steps": rows})
    for gi, g in enumerate(sk.unordered, 1):
        chains = " | ".join(", ".join(str(k + 1) for k in c) for c in g)
        con.print(f"unordered group {gi}: chains of steps {chains} may run in any order")
    for a in sk.report.get("set_aside", ()):
        con.print(f"set aside when learning: {a['demo']}: {a['reason']}")
    return 0


def _resumed_jobs(path: Path, keys: set) -> dict[str, dict]:
    """The finished jobs of the sweep in ``path``, by key, for ``--resume``; a file that is not an eval sweep's, or
    that holds jobs this sweep does not run (they would be dropped from it), is refused and left as it is."""
    import json

    from ..files import LocatedError, read_text

    try:
        jobs = json.loads(read_text(path, "sweep file"))["jobs"]
        old = {j["key"]: j for j in jobs}
        if not all(isinstance(j, dict) and {"rows", "model"} <= set(j) for j in jobs):
            raise TypeError
    except (ValueError, KeyError, TypeError, AttributeError, RecursionError):
        raise LocatedError(path, None, "--resume: expected the JSON an eval --json writes ({jobs: [...]})") from None
    other = [k for k in old if k not in keys]
    if other:
        raise LocatedError(
            path,
            None,
            f"--resume: this file holds {len(other)} job(s) of sets or learners this sweep does not run "
            "(resuming would drop them); give the same sets and learners, or another --json file",
        )
    return old


def cmd_eval(args) -> int:
    """EDS / SD per demonstration; structural accuracy, partial order and held-out likelihood per set."""
    import json

    from rich.table import Table

    from .. import learn
    from ..evaluate import evaluate_set, plot, summary
    from ..run.pool import Failed, run_all

    sets = demo_sets(args.sources)
    names = [n.strip() for n in args.learner.split(",") if n.strip()]
    jobs = []
    for dset in sets:
        for name in names:
            params = {**dset.learner_params, **settings(args.set)} if name == dset.learner else settings(args.set)
            learn.check_params(name, params)  # a bad hyperparameter is refused before any work
            sizes = [n for n in range(2, 9) if n <= len(dset.demos)]
            jobs.append((dset, name, params, sizes, args.repeats, args.models))
    if args.resume and not args.json:
        print("error: --resume continues the sweep written to --json FILE; give the file", file=sys.stderr)
        return 2

    def key(job) -> str:
        dset, name, params, sizes, repeats, models = job
        return json.dumps([dset.name, name, params, sizes, repeats, bool(models)], sort_keys=True)

    finished: dict[int, dict] = {}
    if args.resume and Path(args.json).exists():
        old = _resumed_jobs(Path(args.json), {key(job) for job in jobs})
        finished = {i: old[key(job)] for i, job in enumerate(jobs) if key(job) in old}

    def record(i, res) -> None:
        if not isinstance(res, Failed):
            finished[i] = {"key": key(jobs[i]), "rows": res[0], "model": res[1]}
            if args.json:  # as each job finishes: an interrupted sweep resumes from here
                atomic_write(args.json, json.dumps({"jobs": [finished[k] for k in sorted(finished)]}, indent=2))

    todo = [i for i in range(len(jobs)) if i not in finished]
    with progress() as bar:
        task = bar.add_task("sets x learners: segmenting and fitting subsets", total=len(jobs), completed=len(finished))

        def done(k, res) -> None:
            record(todo[k], res)
            bar.advance(task, 1)
            debug(f"{jobs[todo[k]][0].name} / {jobs[todo[k]][1]}: {'failed' if isinstance(res, Failed) else 'done'}")

        results = run_all(
            evaluate_set, [jobs[i] for i in todo], workers=args.workers, scheduler=args.scheduler, on_result=done
        )
    for i, res in zip(todo, results):
        if isinstance(res, Failed):
            print(f"error: {jobs[i][0].name} / {jobs[i][1]}: {res.error}", file=sys.stderr)
            return 1
    rows, models = [], []
    for i in range(len(jobs)):
        rows += finished[i]["rows"]
        if finished[i]["model"] is not None:
            models.append(finished[i]["model"])
    summ = summary(rows)
    sa = {(m["task"], m["learner"]): m["structural_accuracy_by_n"] for m in models}
    po = {(m["task"], m["learner"]): m.get("partial_order_by_n", {}) for m in models}
    aside = {(m["task"], m["learner"]): m.get("set_aside_by_n", {}) for m in models}
    table = Table(
        title="EDS: labelled events found in order; SD: (generated - labelled) / labelled; "
        "SA: structural accuracy by number of training demonstrations"
    )
    for col in ("set", "learner", "demos", "EDS", "SD", "SA (n: value)"):
        table.add_column(col)
    for r in summ:
        by_n = sa.get((r["set"], r["learner"]), {})
        table.add_row(
            r["set"],
            r["learner"],
            str(r["demos"]),
            f"{r['eds']:.2f}",
            f"{r['sd']:+.2f}",
            "  ".join(f"{n}: {v:.2f}" for n, v in by_n.items()) or "-",
        )
    con = console()
    con.print(table)
    extra = [(k, po[k], aside[k]) for k in po if po[k] or any(aside[k].values())]
    if extra:
        xt = Table(
            title="partial order recovered (every order the reference admits) and demonstrations set aside, "
            "by number of training demonstrations"
        )
        for col in ("set", "learner", "partial order (n: value)", "set aside per fit (n: mean)"):
            xt.add_column(col)
        for (sname, lname), p_, a_ in extra:
            xt.add_row(
                sname,
                lname,
                "  ".join(f"{n}: {v:.2f}" for n, v in p_.items()) or "-",
                "  ".join(f"{n}: {v:.1f}" for n, v in a_.items()),
            )
        con.print(xt)
    marked = [r for r in rows if r.get("corrupted")]
    for r in marked:
        con.print(
            f"left out of the means (marked corrupted in its set file): {r['file']} "
            f"({r['learner']}: EDS {r['eds']}, {r['events_generated']} events for {r['events_labelled']} labels)"
        )
    if models and any(m["heldout_loglik_by_n"] for m in models):
        mt = Table(title="held-out log-likelihood by number of training demonstrations")
        for col in ("task", "learner", "n: mean log-likelihood of the held-out demonstrations"):
            mt.add_column(col)
        for m in models:
            mt.add_row(
                m["task"], m["learner"], "  ".join(f"{n}: {v:.1f}" for n, v in m["heldout_loglik_by_n"].items()) or "-"
            )
        con.print(mt)
    if args.json:
        jobs_done = [finished[i] for i in range(len(jobs))]
        atomic_write(
            args.json, json.dumps({"demos": rows, "summary": summ, "tasks": models, "jobs": jobs_done}, indent=2)
        )
        print(f"wrote {args.json}")
    if args.plot:
        print(f"wrote {plot(summ, models, args.plot)}")
    return 0


def add_commands(sub) -> None:
    """Add this module's commands to the ``sparta-bt`` subparsers ``sub``."""
    lp = sub.add_parser("learners", help="the installed learner plugins and their hyperparameters")
    json_arg(lp)
    lp.set_defaults(func=cmd_learners)

    learn = sub.add_parser("learn", help="learn a task skeleton from demonstrations")
    learn.add_argument("source", metavar="TASK.yaml|DEMO_DIR")
    learn.add_argument("-o", "--output", required=True, metavar="skeleton.yaml", type=out_path(".yaml", ".yml"))
    learn.add_argument("--learner", default=None, help="learner plugin (default: the task's, else sparta)")
    learn.add_argument("--set", action="append", metavar="KEY=VALUE", help="a hyperparameter (repeatable)")
    learn.set_defaults(func=cmd_learn)

    seg = sub.add_parser("segment", help="segment one demonstration and draw MI, edges, rest and events")
    seg.add_argument("file", metavar="DEMO")
    seg.add_argument("-o", "--output", required=True, metavar="seg.png", type=out_path(*IMAGE))
    seg.add_argument("--learner", default="sparta")
    seg.add_argument("--set", action="append", metavar="KEY=VALUE", help="a hyperparameter (repeatable)")
    seg.add_argument(
        "--json", metavar="FILE", type=out_path(".json"), help="also write the events, labels and their pairing"
    )
    seg.set_defaults(func=cmd_segment)

    ssub = group(sub, "skeleton", "inspect task skeletons")
    show = ssub.add_parser("show", help="steps, reference objects, goal means and spreads")
    show.add_argument("file", metavar="skeleton.yaml")
    json_arg(show)
    show.set_defaults(func=cmd_skeleton_show)

    ev = sub.add_parser("eval", help="EDS / SD on labelled demonstrations; structural accuracy on tasks")
    ev.add_argument("sources", nargs="+", metavar="DIR_OR_TASK")
    ev.add_argument("--learner", default="sparta", help="comma-separated learner plugins (default: sparta)")
    ev.add_argument("--set", action="append", metavar="KEY=VALUE", help="a hyperparameter (repeatable)")
    ev.add_argument("--json", metavar="FILE", type=out_path(".json"), help="also write machine-readable results")
    ev.add_argument("--plot", metavar="FILE.png", type=out_path(*IMAGE), help="also draw the results")
    ev.add_argument(
        "--models",
        action="store_true",
        help="also fit models on training subsets for sets without a reference (held-out likelihood)",
    )
    parallel_args(ev, "sets x learners")
    ev.add_argument(
        "--repeats", type=int_arg(1, 100000), default=10, help="random training subsets per size (default 10)"
    )
    ev.set_defaults(func=cmd_eval)
