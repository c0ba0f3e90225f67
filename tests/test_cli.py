import argparse
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

from conftest import ROOT, boxed_scenes, requires_boxed

from sparta_bt import cli


def run(*args):
    return subprocess.run([sys.executable, "-m", "sparta_bt.cli", *args], capture_output=True, text=True)


def commands(parser, prefix=()):
    """Every command path of the parser, e.g. ('demos', 'info')."""
    yield prefix
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from commands(sub, prefix + (name,))


def test_help_on_every_command():
    paths = list(commands(cli.build_parser()))
    assert ("demos", "import") in paths and ("run",) in paths
    for path in paths:
        r = run(*path, "--help")
        assert r.returncode == 0, (path, r.stderr)
        assert "usage: sparta-bt" in r.stdout


def test_version():
    r = run("--version")
    assert r.returncode == 0 and re.match(r"sparta-bt \d+\.\d+", r.stdout)


def test_run_in_the_simulation(tmp_path):
    out = tmp_path / "stack"
    stack = ("run", str(ROOT / "tasks" / "stack.yaml"), "--sim", "--seed", "2")
    r = run(
        *stack,
        "-o",
        str(out),
        "--record",
        str(tmp_path / "frames"),
    )
    assert "task achieved" in r.stdout, r.stdout + r.stderr
    assert r.returncode == 0
    assert {p.name for p in out.iterdir()} >= {"skeleton.yaml", "tree.xml", "trace.jsonl", "report.json"}
    import json

    report = json.loads((out / "report.json").read_text())
    import imageio.v2 as imageio

    video = tmp_path / "frames" / "run.mp4"
    assert f"recorded {video}" in r.stdout and report["video"] == str(video)
    with imageio.get_reader(video) as reader:
        meta = reader.get_meta_data()
        frames = reader.count_frames()
        first = reader.get_data(0)
    assert meta["fps"] == 10 and abs(frames - 10 * report["sim_time_s"]) <= 2  # 10 frames per simulated second
    assert first.shape == (480, 640, 3)
    assert (tmp_path / "frames" / "last.png").is_file()
    places = {k: v for k, v in report["nodes"].items() if k.endswith(" / Place blue_block with right arm")}
    assert len(places) == 1 and next(iter(places.values()))["status"] == "success"
    assert all(k.startswith("stack / Steps ") for k in report["nodes"])  # keyed by the path from the root
    r = run("trace", "show", str(out / "trace.jsonl"))
    assert r.returncode == 0 and "Grasp green_block" in r.stdout and "object=green_block" in r.stdout
    r = run("tree", "show", str(out / "tree.xml"))
    assert r.returncode == 0 and "Place blue_block with right arm" in r.stdout
    r = run("tree", "render", str(out / "tree.xml"), "-o", str(tmp_path / "tree.svg"))
    assert r.returncode == 0 and (tmp_path / "tree.dot").exists()
    dot = (tmp_path / "tree.dot").read_text()
    boxes = [line for line in dot.splitlines() if "[label=" in line]
    edges = [line for line in dot.splitlines() if " -> " in line]
    assert len(boxes) == len(ET.parse(out / "tree.xml").getroot().find("BehaviorTree").findall(".//*"))
    assert len(edges) == len(boxes) - 1  # a tree: names with ':' do not merge nodes

    # an edited tree is not lost to the next run: it is kept beside the new one, and the run says so
    edited = (out / "tree.xml").read_text().replace('num_attempts="3"', 'num_attempts="4"', 1)
    (out / "tree.xml").write_text(edited)
    # run as edited first (the README's loop): the folder's tree is still the user's, not sparta-bt's
    r = run(*stack, "--tree", str(out / "tree.xml"), "-o", str(out))
    assert r.returncode == 0 and (out / "tree.xml").read_text() == edited, r.stdout + r.stderr
    r = run(*stack, "-o", str(out))
    assert r.returncode == 0 and "kept the edit as" in r.stdout, r.stdout
    assert (out / "tree.edited.xml").read_text() == edited and (out / "tree.xml").read_text() != edited
    r = run(*stack, "-o", str(out))
    assert "kept the edit" not in r.stdout and not (out / "tree.edited.2.xml").exists()  # what it wrote itself


def test_bridge_serve_errors_are_one_line():
    r = run("bridge", "serve", "--ros")
    assert r.returncode == 2 and "needs ROS 1 with rospy" in r.stderr and "Traceback" not in r.stderr
    r = run("bridge", "serve")
    assert r.returncode == 2 and "serve what?" in r.stderr


def test_run_without_sim_or_bridge_says_what_is_missing():
    r = run("run", str(ROOT / "tasks" / "stack.yaml"))
    assert r.returncode == 2 and "--sim" in r.stderr and "--bridge" in r.stderr
    r = run("run", str(ROOT / "tasks" / "stack.yaml"), "--bridge", "tcp://127.0.0.1:1")
    assert r.returncode == 2 and "tcp://127.0.0.1:1: no reply" in r.stderr


def test_bad_file_is_one_located_error_line(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("t,object,manipulator,visible,x,y,z,qx,qy,qz,qw\n0,a,0,1,1,2,3,0,0,0,2\n")
    r = run("demos", "info", str(p))
    assert r.returncode == 2
    assert r.stderr.strip() == f"error: {p}:2: column 'qx,qy,qz,qw': quaternion norm 2 is not 1 (tolerance 0.001)"
    assert "Traceback" not in r.stderr


def test_every_benchmark_runs_small_and_reports_every_figure_with_its_target(tmp_path):
    """``sparta-bt bench --small``: every benchmark, each figure in the JSON with its value, unit, target and whether
    it was met, and in the printed table (the values are the machine's; the names and targets are the claims)."""
    import json

    from sparta_bt.bench import BENCHES

    out = tmp_path / "b.json"
    r = run("bench", "--small", "--json", str(out))
    assert r.returncode == 0, r.stderr
    got = json.loads(out.read_text())
    assert set(got) == set(BENCHES)
    bridge = {}
    for rate in ("500Hz", "1000Hz"):
        bridge[f"bridge round trip at {rate}, median"] = "<= 0.3"
        bridge[f"bridge round trip at {rate}, p99"] = "<= 1"
        bridge[f"bridge states lost at {rate}"] = "<= 0"
    targets = {
        "demo-io": {"read a CSV demonstration": "<= 1000"},
        "learn": {"SparTa fit": "<= 0.5"},
        "robot": {"FK + 6x8 Jacobian, median": "<= 10"},
        "control": {"control tick, piqp-dense, median": "<= 100"},
        "bridge": bridge,
        "sim": {"toast run, simulated over execution time": ">= 10"},
    }
    table = r.stdout[r.stdout.index("reference (same run)") :]
    for name, result in got.items():
        by_name = {f["name"]: f for f in result["figures"]}
        for f in result["figures"]:
            assert isinstance(f["value"], float) and f["unit"], f
            assert (f["met"] is None) == (f["target"] is None), f
            assert f"{name}: {f['name']}" in table, f
        for fig, target in targets[name].items():
            assert by_name[fig]["target"] == target, (name, fig)
    assert got["sim"]["succeeded"] == 1


@requires_boxed
def test_import_info_plot(tmp_path):
    scene = boxed_scenes()[1]
    r = run("demos", "import", "boxed", str(scene), "-o", str(tmp_path))
    assert r.returncode == 0, r.stderr
    csv = tmp_path / f"{scene.name}.csv"
    r = run("demos", "info", str(tmp_path))
    assert r.returncode == 0 and scene.name in r.stdout and "right_hand" in r.stdout
    r = run("demos", "plot", str(csv), "-o", str(tmp_path / "p.png"))
    assert r.returncode == 0 and (tmp_path / "p.png").stat().st_size > 10_000


def test_readme_commands_are_what_ci_runs():
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    for marker in ("ci:install", "ci:test"):
        assert f"<!-- {marker} -->" in readme
        assert marker in ci
    assert "set -euo pipefail" in ci


def test_every_table_command_writes_its_rows_as_json(tmp_path):
    """``--json FILE`` on every command that prints rows (demos info, learners, skeleton show, trace show,
    segment, check, eval, eval-run): the rows, as JSON."""
    import json
    from unittest.mock import ANY

    from sparta_bt.run import learn_task, run_task
    from sparta_bt.task import load_task

    task = load_task(ROOT / "tasks" / "tray_carry.yaml")
    skeleton = learn_task(task)
    skeleton.save(tmp_path / "sk.yaml")
    run_task(task, seed=5000, skeleton=skeleton, out_dir=tmp_path / "run")
    demos = ROOT / "tasks" / "tray_carry" / "demos"
    cases = {
        ("demos", "info", str(demos)): lambda j: len(j["demonstrations"]) == 8 and j["demonstrations"][0]["frames"] > 0,
        ("learners",): lambda j: (
            {"sparta", "merlo"} <= set(j["learners"])
            and j["learners"]["sparta"]["alpha_MI"] == {"default": 0.18, "unit": "nats", "meaning": ANY}
            and all(p["meaning"] and p["unit"] for learner in j["learners"].values() for p in learner.values())
        ),
        ("skeleton", "show", str(tmp_path / "sk.yaml")): lambda j: j["steps"] and "goals" in j["steps"][0],
        ("trace", "show", str(tmp_path / "run" / "trace.jsonl")): lambda j: (
            {1} <= {r["uid"] for r in j["records"]} and all(isinstance(r["uid"], int) for r in j["records"])
        ),
        ("segment", str(demos / "demo_05.csv"), "-o", str(tmp_path / "seg.png")): lambda j: (
            set(j) >= {"labelled", "generated", "pairing", "eds", "sd"}
            and len(j["pairing"]) == len(j["labelled"]) == 4
            and None in j["pairing"]  # this recording's labels say "cup, tray" where the learner sees two grasps
            and j["eds"] == 0
        ),
        ("check", str(ROOT / "tasks" / "tray_carry.yaml"), str(demos / "demo_00.csv")): lambda j: (
            [f["ok"] for f in j["files"]] == [True, True] and "what" in j["files"][1]
        ),
        ("eval", str(ROOT / "tasks" / "tray_carry.yaml"), "--repeats", "1", "--workers", "1"): lambda j: (
            set(j) >= {"demos", "summary", "tasks"}
            and len(j["demos"]) == 8
            and set(j["summary"][0]) >= {"set", "learner", "eds", "sd"}
            and j["tasks"][0]["structural_accuracy_by_n"]
            and all(isinstance(v, float) for v in j["tasks"][0]["heldout_loglik_by_n"].values())
        ),
        (
            "eval-run",
            str(ROOT / "tasks" / "tray_carry.yaml"),
            *("--episodes", "1", "--first-seed", "5000", "--workers", "1"),
            *("--skeleton", str(tmp_path / "sk.yaml"), "--runs", str(tmp_path / "runs")),
        ): lambda j: set(j) >= {"task", "seeds", "success_rate", "episodes"} and len(j["episodes"]) == 1,
    }
    for k, (argv, check) in enumerate(cases.items()):
        out = tmp_path / f"t{k}.json"
        r = run(*argv, "--json", str(out))
        assert r.returncode == 0, (argv, r.stderr)
        assert f"wrote {out}" in r.stdout
        assert check(json.loads(out.read_text())), argv


def test_plot_commands_write_images(tmp_path):
    """``demos plot``, ``segment`` and ``eval --plot`` each write a PNG."""
    demo = ROOT / "tasks" / "tray_carry" / "demos" / "demo_05.csv"
    cases = {
        "demo.png": ("demos", "plot", str(demo), "--window", "0.4"),
        "seg.png": ("segment", str(demo)),
        "eval.png": ("eval", str(ROOT / "tasks" / "tray_carry.yaml"), "--repeats", "1", "--workers", "1", "--plot"),
    }
    for name, argv in cases.items():
        out = tmp_path / name
        r = run(*argv, *([] if argv[-1] == "--plot" else ["-o"]), str(out))
        assert r.returncode == 0, (argv, r.stderr)
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20_000, argv
    r = run("segment", str(demo), "-o", str(tmp_path / "s.png"))
    assert "missed label 3: add(cup, tray -> right_hand) @ 17.15s" in r.stdout and "EDS 0, SD +0.25" in r.stdout


def test_quiet_and_verbose(tmp_path):
    """``-q`` leaves out progress (bars, learning lines), ``-v`` adds debug lines; before or after the command."""
    task = str(ROOT / "tasks" / "tray_carry.yaml")
    normal = run("learn", task, "-o", str(tmp_path / "a.yaml"))
    quiet = run("-q", "learn", task, "-o", str(tmp_path / "b.yaml"))
    after = run("learn", task, "-o", str(tmp_path / "c.yaml"), "--quiet")
    verbose = run("-v", "learn", task, "-o", str(tmp_path / "d.yaml"))
    for r in (normal, quiet, after, verbose):
        assert r.returncode == 0, r.stderr
        assert "wrote" in r.stdout and "1. grasp" in r.stdout  # the results, always
    assert "segmenting 8 demonstrations" in normal.stdout
    assert "segmenting" not in quiet.stdout and "segmenting" not in after.stdout
    assert "debug:" in verbose.stdout and "debug:" not in normal.stdout
    r = run("-q", "-v", "learners")
    assert r.returncode == 2 and ("give one" in r.stderr or "not allowed" in r.stderr)
