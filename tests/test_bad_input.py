"""Each reproduction of a bad file, path or argument that once crashed, hung or passed silently.

Every case runs the real command line (in this process, as ``test_fuzz`` does, or in a
subprocess where a run is interrupted) and checks the one ``error:`` line, or that the data
already on disk is still there.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT
from test_fuzz import DEMO, SKELETON_TEXT, TREE_TEXT, run_cli

TOAST = (
    (ROOT / "tasks" / "toast.yaml")
    .read_text()
    .replace("../robots/pr2/pr2.yaml", str(ROOT / "robots" / "pr2" / "pr2.yaml"))
    .replace("dir: toast/demos", f"dir: {ROOT / 'tasks' / 'toast' / 'demos'}")
)


def refused(argv, *expect) -> str:
    """The one error line of a refused command; it contains every string of ``expect``."""
    rc, out, err = run_cli([str(a) for a in argv])
    lines = [ln for ln in err.splitlines() if "error:" in ln]
    assert rc == 2 and len(lines) == 1 and "Traceback" not in err, (rc, err[-1500:])
    for e in expect:
        assert e.lower() in lines[0].lower(), lines[0]
    return lines[0]


def task_file(tmp_path, old=None, new=None, text=None, name="task.yaml") -> Path:
    src = TOAST if text is None else text
    if old is not None:
        assert old in src, old
        src = src.replace(old, new, 1)
    p = tmp_path / name
    p.write_text(src)
    return p


# ---- 6. encodings and nesting ----------------------------------------------------------------


def test_files_in_another_encoding_are_refused_in_one_line(tmp_path):
    task = tmp_path / "task.yaml"
    task.write_bytes(TOAST.replace("Toast into", "Toast \xe9 into").encode("latin-1"))
    refused(["check", task], str(task), "not utf-8 text", "as UTF-8")
    sk = tmp_path / "sk.yaml"
    sk.write_bytes(("# caf\xe9\n" + SKELETON_TEXT).encode("latin-1"))
    refused(["check", sk], str(sk), "not utf-8")
    tree = tmp_path / "tree.xml"
    tree.write_bytes(TREE_TEXT.replace('name="', 'name="caf\xe9 ', 1).encode("latin-1"))
    refused(["check", tree], str(tree), "not utf-8")


def test_a_tree_that_declares_its_encoding_is_read_and_saved_as_utf8(tmp_path):
    from sparta_bt.tree import xml as tree_xml

    tree = tmp_path / "tree.xml"
    text = TREE_TEXT.replace('encoding="UTF-8"', 'encoding="ISO-8859-1"').replace('name="', 'name="caf\xe9 ', 1)
    tree.write_bytes(text.encode("latin-1"))
    rc, out, err = run_cli(["check", str(tree)])
    assert rc == 0, err
    root = tree_xml.load(tree)
    assert any("café" in n.name for n in root.iterate())
    saved = tree_xml.save(tree_xml.read_text(tree, xml=True), tmp_path / "copy.xml")
    assert 'encoding="UTF-8"' in saved.read_text(encoding="utf-8") and "café" in saved.read_text(encoding="utf-8")


@pytest.mark.parametrize("suffix", [".yaml", ".xml"])
def test_deep_nesting_is_refused_not_a_recursion_error(tmp_path, suffix):
    p = tmp_path / f"deep{suffix}"
    if suffix == ".yaml":
        p.write_text(TOAST + "deep: " + "[" * 3000 + "]" * 3000 + "\n")
        refused(["check", p], str(p), "nested deeper than 64")
    else:
        inner = "<Sequence>" * 3000 + "</Sequence>" * 3000
        p.write_text(TREE_TEXT.replace('<BehaviorTree ID="fuzz">', '<BehaviorTree ID="fuzz">' + inner, 1))
        refused(["check", p], str(p), "nested deeper than 64")


# ---- 7. alias bombs ----------------------------------------------------------------------------

BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"a{k}: &i{'' if k == 8 else k} [{', '.join([('*a' if k == 0 else f'*i{k - 1}')] * 9)}]\n" for k in range(9)
)


def test_alias_bombs_are_refused_at_once(tmp_path):
    task = task_file(tmp_path, "table: {size: [0.8, 1.2, 0.72]", "table: {size: *i")
    task.write_text(BOMB + task.read_text())
    sk = tmp_path / "sk.yaml"
    sk.write_text(BOMB + SKELETON_TEXT.replace("format_version: 1", "format_version: *i"))
    from sparta_bt.demo import write_csv

    demo = tmp_path / "demo.csv"
    write_csv(DEMO, demo)
    events = tmp_path / "demo.events.yaml"
    events.write_text(BOMB + events.read_text().replace('"type": "add"', '"type": *i', 1))
    for path in (task, sk, demo):
        t0 = time.perf_counter()
        line = refused(["check", path], "are not allowed here")
        assert time.perf_counter() - t0 < 5 and len(line) < 400


# ---- 8. task fields ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "old,new,expect",
    [
        ("pose: {xyz: [0.6, -0.36, table]}", "pose: {xyz: [0.6, -0.36, table], rpy: upright}", "field 'rpy'"),
        ("pose: {xyz: [0.6, -0.36, table]}", "pose: {xyz: [0.6, -0.36, table], rpy: [0, 0]}", "field 'rpy'"),
        ("count: 8", "count: eight", "field 'count'"),
        ("colour: [0.86, 0.64, 0.36]", "colour: [red, green, blue]", "field 'colour'"),
        ("base: [0.2, 0.05, 0.0]", "base: here", "field 'base'"),
        ("size: [0.10, 0.03, 0.14]", "size: [.nan, 0.03, 0.14]", "field 'size'"),
        ("size: [0.10, 0.03, 0.14]", "size: [.inf, 0.03, 0.14]", "field 'size'"),
        ("mass: 0.06", "mass: .nan", "field 'mass'"),
        ("mass: 0.06", "mass: .inf", "field 'mass'"),
        ("rate: 20", "rate: 0", "field 'rate'"),
        ("seed: 1000", "seed: -4", "field 'seed'"),
        ("noise_pos: 0.002", "noise_pos: .nan", "field 'noise_pos'"),
    ],
)
def test_task_fields_are_checked_with_their_line(tmp_path, old, new, expect):
    p = task_file(tmp_path, old, new)
    line = refused(["check", p], expect)
    k = next(
        i
        for i, ln in enumerate(p.read_text().splitlines(), 1)
        if new.split(":")[0].strip() in ln and (new.split(": ", 1)[-1].split(",")[0] in ln)
    )
    assert line.startswith(f"error: {p}:{k}:"), line


def test_time_limit_nan_and_inf_are_refused(tmp_path):
    for v in (".nan", ".inf", "-3"):
        p = task_file(
            tmp_path,
            text=TOAST.rstrip("\n") + f"\ntime_limit: {v}\n"
            if "time_limit" not in TOAST
            else TOAST.replace("time_limit:", f"time_limit: {v} #"),
        )
        refused(["check", p], "field 'time_limit'")


def test_a_task_without_robot_uses_the_shipped_pr2(tmp_path):
    from sparta_bt.task import load_task

    lines = [ln for ln in TOAST.splitlines() if not ln.startswith("robot:")]
    p = task_file(tmp_path, text="\n".join(lines) + "\n")
    task = load_task(p)
    assert task.robot_config == "pr2"
    from sparta_bt.robot import load_robot

    assert load_robot(task.robot_config).arms


def test_learn_uses_the_tasks_learner(tmp_path):
    p = (
        task_file(tmp_path, "learner: {name: sparta", "learner: {name: merlo")
        if "learner: {name: sparta" in TOAST
        else task_file(tmp_path, text=TOAST.rstrip("\n") + "\nlearner: {name: merlo}\n")
    )
    out = tmp_path / "sk.yaml"
    rc, _, err = run_cli(["learn", str(p), "-o", str(out)])
    assert rc == 0, err
    from sparta_bt.skeleton import TaskSkeleton

    assert TaskSkeleton.load(out).learner == "merlo"


# ---- 9. skeleton and demonstration values ------------------------------------------------------------


def test_skeleton_errors_have_lines_and_no_python_internals(tmp_path):
    p = tmp_path / "sk.yaml"
    p.write_text(SKELETON_TEXT.replace("mean: [", "mean: [[1, 2], ", 1))
    line = refused(["skeleton", "show", p], str(p) + ":", "mean")
    assert "setting an array element" not in line and "ValueError" not in line


@pytest.mark.parametrize("scale", ["1.0e-300", ".nan"])
def test_useless_covariances_are_refused_before_a_run(tmp_path, scale):
    import yaml

    doc = yaml.safe_load(SKELETON_TEXT)
    doc["steps"][1]["goals"][0]["cov"] = [[0.0] * 6 for _ in range(6)]
    text = yaml.safe_dump(doc, sort_keys=False, default_flow_style=None)
    text = text.replace("cov: [[0.0, 0.0", f"cov: [[{scale}, 0.0", 1)
    p = tmp_path / "sk.yaml"
    p.write_text(text)
    refused(["skeleton", "show", p], str(p) + ":", "cov")


def test_a_nan_goal_is_refused_by_skeleton_show(tmp_path):
    p = tmp_path / "sk.yaml"
    text = SKELETON_TEXT
    k = text.index("mean: [") + len("mean: [")
    p.write_text(text[:k] + ".nan, " + text[text.index(",", k) + 1 :])
    refused(["skeleton", "show", p], str(p) + ":", "mean")


def test_npz_poses_must_be_rigid_transforms(tmp_path):
    from sparta_bt.demo import write_npz

    p = tmp_path / "d.npz"
    write_npz(DEMO, p)
    with np.load(p) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["poses"] = arrays["poses"].copy()
    f, o = np.argwhere(arrays["visible"])[5]
    arrays["poses"][f, o, :3, :3] *= 2.0
    np.savez(p, **arrays)
    refused(["check", p], str(p), "not a rigid transform", f"frame {f}")


def test_one_far_row_is_refused_with_its_line(tmp_path):
    from sparta_bt.demo import write_csv

    p = tmp_path / "d.csv"
    write_csv(DEMO, p)
    lines = p.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ",block,0,1," in ln)
    row = lines[k].split(",")
    row[6] = "1e30"
    lines[k] = ",".join(row)
    p.write_text("\n".join(lines) + "\n")
    refused(["check", p], f"{p}:{k + 1}:", "column 'z'", "plausible")


def test_a_utf8_bom_csv_reads(tmp_path):
    from sparta_bt.demo import load, write_csv

    p = tmp_path / "d.csv"
    write_csv(DEMO, p)
    p.write_bytes(b"\xef\xbb\xbf" + p.read_bytes())
    assert load(p).equals(DEMO)


def test_time_going_back_is_reported_without_numpy_reprs(tmp_path):
    from sparta_bt.demo import write_csv

    p = tmp_path / "d.csv"
    write_csv(DEMO, p)
    lines = p.read_text().splitlines()
    lines[-1] = "0.5" + lines[-1][lines[-1].index(",") :]
    p.write_text("\n".join(lines) + "\n")
    line = refused(["check", p], "time goes backwards")
    assert "np.float64" not in line


# ---- 10. tree ports ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "old,new,expect",
    [
        ('num_attempts="3"', 'num_attempts="maybe"', "num_attempts"),
        ('timeout="', 'timeout="nan" x="', "timeout"),
    ],
)
def test_tree_port_values_are_checked(tmp_path, old, new, expect):
    p = tmp_path / "tree.xml"
    assert old in TREE_TEXT
    text = TREE_TEXT.replace(old, new, 1)
    if new.startswith('timeout="nan"'):
        import re

        text = re.sub(r'timeout="nan" x="[^"]*"', 'timeout="nan"', text, count=1)
    p.write_text(text)
    refused(["check", p], f"{p}:", expect)


def _trees(bodies: dict, main: str = "main") -> str:
    return (
        f'<root BTCPP_format="4" main_tree_to_execute="{main}">'
        + "".join(f'<BehaviorTree ID="{k}">{v}</BehaviorTree>' for k, v in bodies.items())
        + "</root>"
    )


@pytest.mark.parametrize(
    "case, expect",
    [
        ("fan-out", "more than 10000 nodes with its SubTrees expanded"),  # 10^8 nodes: it hung
        ("chain", "nested deeper than 64 levels with the SubTrees expanded"),  # a RecursionError
        ("duplicate", "a second <BehaviorTree ID='main'>"),  # the second was built, the first checked
    ],
)
def test_a_tree_that_subtrees_make_huge_or_that_hides_a_second_main_tree_is_refused(tmp_path, case, expect):
    if case == "fan-out":  # eight trees, each of ten SubTrees of the next: 2 KB of XML
        fan = "<Sequence>" + '<SubTree ID="t{}"/>' * 10 + "</Sequence>"
        text = _trees(
            {
                "main": '<SubTree ID="t1"/>',
                **{f"t{k}": fan.format(*[k + 1] * 10) for k in range(1, 8)},
                "t8": "<AlwaysSuccess/>",
            }
        )
    elif case == "chain":  # forty trees, each ten Sequences deep around a SubTree of the next
        deep = lambda inner: "<Sequence>" * 10 + inner + "</Sequence>" * 10  # noqa: E731
        text = _trees(
            {
                "main": '<SubTree ID="t1"/>',
                **{f"t{k}": deep(f'<SubTree ID="t{k + 1}"/>') for k in range(1, 40)},
                "t40": "<AlwaysSuccess/>",
            }
        )
    else:
        text = _trees({"main": "<AlwaysSuccess/>"}).replace(
            "</root>", '<BehaviorTree ID="main"><Sleep msec="-5"/></BehaviorTree></root>'
        )
    p = tmp_path / "tree.xml"
    p.write_text(text)
    refused(["check", p], f"{p}:", expect)


def test_a_parallel_count_from_the_blackboard_is_left_to_the_run(tmp_path):
    p = tmp_path / "tree.xml"
    p.write_text(
        _trees(
            {
                "main": '<Sequence><Script code="n := 2"/><Parallel success_count="{n}"><AlwaysSuccess/>'
                "<AlwaysSuccess/></Parallel></Sequence>"
            }
        )
    )
    rc, out, err = run_cli(["check", str(p)])
    assert rc == 0 and "Traceback" not in err, err


# ---- 11. output paths ----------------------------------------------------------------------------


def test_outputs_are_checked_before_any_work(tmp_path):
    (tmp_path / "a_file").write_text("keep")
    task = str(ROOT / "tasks" / "stack.yaml")
    cases = [
        (["learn", task, "-o", "/sys/sk.yaml"], "/sys"),
        (["eval", task, "--json", "/sys/e.json"], "/sys"),
        (["sim", "show", task, "-o", "/sys/s.png"], "/sys"),
        (["run", task, "--sim", "-o", str(tmp_path / "a_file")], "is a file"),
        (["learn", task, "-o", str(tmp_path) + "/"], "expected a file name"),
        (["learn", task, "-o", str(tmp_path / "d.yaml") + "/"], "is a folder"),
        (["demos", "plot", str(ROOT / "tasks" / "stack" / "demos" / "demo_00.csv"), "-o", "/sys/p.png"], "/sys"),
        (["eval-run", task, "--runs", str(tmp_path / "a_file")], "is a file"),
        (["bridge", "keygen", str(tmp_path / "a_file")], "is a file"),
    ]
    for argv, expect in cases:
        t0 = time.perf_counter()
        refused(argv, expect)
        assert time.perf_counter() - t0 < 5, argv  # before learning or evaluating
    assert (tmp_path / "a_file").read_text() == "keep"
    assert not [p for p in tmp_path.rglob("*") if p.name.startswith(".")], "a temporary file was left behind"


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    from sparta_bt.files import OutputError, atomic_write

    target = tmp_path / "f.txt"
    target.write_text("old")

    def boom(fh):
        fh.write(b"half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(target, boom)
    assert target.read_text() == "old" and sorted(os.listdir(tmp_path)) == ["f.txt"]
    with pytest.raises(OutputError):
        atomic_write("/proc/none/f.txt", "x")


def test_check_output_sees_read_only_folders(tmp_path, monkeypatch):
    from sparta_bt import files

    monkeypatch.setattr(files.os, "access", lambda p, mode: False)
    with pytest.raises(files.OutputError, match="read-only"):
        files.check_output(tmp_path / "x.json")


# ---- 12. data already written --------------------------------------------------------------------


def test_a_refused_tree_does_not_replace_the_runs_tree(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "tree.xml").write_text(TREE_TEXT)
    bad = tmp_path / "bad.xml"
    bad.write_text(TREE_TEXT.replace('num_attempts="3"', 'num_attempts="maybe"', 1))
    refused(["run", str(ROOT / "tasks" / "stack.yaml"), "--sim", "--tree", bad, "-o", out], str(bad))
    assert (out / "tree.xml").read_text() == TREE_TEXT


@pytest.mark.parametrize(
    "old, new, expect",
    [
        ('object="green_block"', 'object="{nokey}"', "port 'object': nothing on the blackboard"),  # NoDataAvailable
        ('object="green_block"', 'object="{who}"', "port 'object': unknown object 'ghost'"),  # a KeyError in a skill
        ('timeout="40"', 'timeout="{who}"', "port 'timeout'"),  # a PortError, a ValueError
    ],
)
def test_a_port_value_from_the_blackboard_that_cannot_be_used_stops_the_run_in_one_line(tmp_path, old, new, expect):
    """``check`` cannot know what a ``{key}`` will hold; when the node runs, a value it cannot use stops the run
    with one line naming the node and the port (it ended in a traceback), and report.json says why."""
    grasp = (
        '<Grasp name="Grasp green_block with right arm" object="green_block" arm="right" timeout="40"'
        ' mean="0 0 0.094 3.13 -0.03 -0.01" sd="0.005 0.005 0.005 0.025 0.025 0.02"/>'
    )
    body = f"""<Sequence name="s"><Script code="who := 'ghost'"/>{grasp.replace(old, new, 1)}</Sequence>"""
    tree = tmp_path / "tree.xml"
    tree.write_text(
        f'<root BTCPP_format="4" main_tree_to_execute="stack"><BehaviorTree ID="stack">{body}</BehaviorTree></root>'
    )
    out = tmp_path / "run"
    line = refused(["run", str(ROOT / "tasks" / "stack.yaml"), "--sim", "--tree", tree, "-o", out], expect)
    assert "Grasp green_block" in line
    assert expect in json.loads((out / "report.json").read_text())["reason"]


def test_scripts_that_overflow_nest_or_mix_types_fail_as_scripts():
    from sparta_bt.tree import script

    class Board(dict):
        def set(self, k, v):
            self[k] = v

    for code, says in [
        ("-'a'", "unary"),
        ("9" * 400 + " * 1.5", "too large"),
        ("'a' * 99999999999999999999", "longer than"),
        ("-" * 5000 + "1", "nested too deeply"),
        ("1+" * 20000 + "1", "nested too deeply"),
    ]:
        with pytest.raises(script.ScriptError, match=says):
            script.run(code, Board())
    assert script.run("x := 3; x * 2", Board()) == 6


@pytest.mark.parametrize("command", ["demos plot", "segment"])
def test_a_label_outside_the_recording_is_counted_not_drawn(tmp_path, command):
    """A label at t = 1e6 s in a recording of seconds (or labels left relative to a recording on a tracker's
    epoch clock): matplotlib's text layout failed with a raster overflow; now it is counted in the figure."""
    from sparta_bt.demo import write_csv

    p = tmp_path / "demo_00.csv"
    write_csv(DEMO, p)
    p.with_suffix(".events.yaml").write_text("events:\n- {type: add, objects: [block], to: right_hand, t: 1000000.0}\n")
    out = tmp_path / "plot.png"
    rc, _, err = run_cli([*command.split(), str(p), "-o", str(out)])
    assert rc == 0 and out.stat().st_size > 0 and "Traceback" not in err, err


@pytest.mark.parametrize(
    "body, reason",
    [
        ("""<Script name="bad" code="x := -'a'"/>""", "bad: bad operand type for unary -: 'str'"),
        ('<Timeout name="t" msec="300"><Sleep name="z" msec="5000"/></Timeout>', "t: its child ran past 300 ms"),
    ],
)
def test_a_script_or_timeout_that_fails_the_run_says_why(tmp_path, body, reason):
    """The report's reason named only skill nodes' failures: a run that a Script or a Timeout failed said nothing."""
    tree = tmp_path / "tree.xml"
    tree.write_text(
        f'<root BTCPP_format="4" main_tree_to_execute="stack"><BehaviorTree ID="stack"><Sequence name="s">{body}'
        "</Sequence></BehaviorTree></root>"
    )
    rc, out, err = run_cli(
        ["run", str(ROOT / "tasks" / "stack.yaml"), "--sim", "--tree", str(tree), "-o", str(tmp_path / "r")]
    )
    assert rc == 1 and "Traceback" not in err, err
    assert json.loads((tmp_path / "r" / "report.json").read_text())["reason"] == reason


@pytest.mark.parametrize("name", ["..", "."])
def test_a_task_named_by_dots_alone_is_refused(tmp_path, name):
    """``runs/NAME`` would be the working folder's parent (or itself)."""
    p = task_file(tmp_path, "name: toast", f'name: "{name}"')
    refused(["check", p], f"{p}:", "not dots alone")


def test_trace_show_prints_what_the_run_wrote_as_text(tmp_path):
    """A halt line, a node whose name holds rich markup, a message that is not text: shown, not a MarkupError."""
    trace = tmp_path / "trace.jsonl"
    rows = [
        {"t": 0.0, "uid": 2, "node": "Grasp [/] green", "type": "Grasp", "status": "RUNNING", "message": "[red]"},
        {"t": 1.0, "uid": 2, "node": "x", "type": "Grasp", "status": "FAILURE", "message": 5},
        {"t": 5.0, "event": "halted", "message": "the robot side is gone [/]"},
    ]
    trace.write_text("\n".join(json.dumps(r) for r in rows) + "\n")
    rc, out, err = run_cli(["trace", "show", str(trace)])
    assert rc == 0 and "Traceback" not in err, err
    assert "Grasp [/] green" in out and "HALTED" in out and "the robot side is gone [/]" in out


def test_a_goal_rotation_beyond_two_pi_is_refused(tmp_path):
    import re

    p = tmp_path / "tree.xml"
    p.write_text(re.sub(r'mean="([^ ]+ [^ ]+ [^ ]+) [^"]+"', r'mean="\1 1e200 0 0"', TREE_TEXT, count=1))
    refused(["check", p], f"{p}:", "rotation of at most 2 pi")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL])
def test_an_interrupted_run_keeps_its_trace(tmp_path, sig):
    out = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "sparta_bt.cli", "run", str(ROOT / "tasks" / "stack.yaml"), "--sim", "-o", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # as from a terminal: a test session started in the background inherits SIGINT ignored
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        deadline = time.monotonic() + 240
        trace = out / "trace.jsonl"
        while time.monotonic() < deadline and (not trace.exists() or len(trace.read_text().splitlines()) < 5):
            time.sleep(0.2)
        assert trace.exists(), "the run never started"
        proc.send_signal(sig)
        proc.wait(60)
    finally:
        proc.kill()
        proc.wait()
    lines = trace.read_text().splitlines()
    assert len(lines) >= 5 and all(json.loads(ln)["t"] >= 0 for ln in lines)
    if sig == signal.SIGINT:
        report = json.loads((out / "report.json").read_text())
        assert report["success"] is False and "interrupted" in report["reason"]
        assert proc.returncode == 130
    assert not [p for p in out.iterdir() if p.name.startswith(".")], "a temporary file was left behind"
    assert all(p.stat().st_size > 0 for p in out.iterdir())


def test_generate_refuses_to_mix_and_records_seeds(tmp_path):
    import yaml

    folder = tmp_path / "demos"
    folder.mkdir()
    from sparta_bt.demo import write_csv

    write_csv(DEMO, folder / "demo_00.csv")
    before = (folder / "demo_00.csv").read_bytes()
    task = str(ROOT / "tasks" / "stack.yaml")
    refused(["demos", "generate", task, "-n", "1", "-o", folder], str(folder), "--force")
    assert (folder / "demo_00.csv").read_bytes() == before
    rc, out, err = run_cli(["demos", "generate", task, "-n", "1", "--seed", "321", "-o", str(folder), "--force"])
    assert rc == 0, err
    assert (folder / "demo_00.csv").read_bytes() != before
    manifest = yaml.safe_load((folder / "generated.yaml").read_text())
    assert manifest["seeds"] == {"demo_00.csv": 321} and manifest["first_seed"] == 321
    assert sorted(p.name for p in folder.iterdir()) == ["demo_00.csv", "demo_00.events.yaml", "generated.yaml"]


# ---- 13. arguments --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv,expect",
    [
        (["run", "{task}", "--sim", "--seed", "-1"], "--seed"),
        (["eval-run", "{task}", "--episodes", "0"], "--episodes"),
        (["run", "{task}", "--bridge", "tcp://127.0.0.1:notaport"], "notaport"),
        (["sim", "show", "{task}", "-o", "{tmp}/s.png", "--width", "0"], "--width"),
        (["sim", "show", "{task}", "-o", "{tmp}/s.png", "--width", "-5"], "--width"),
        (["learn", "{task}", "-o", "{tmp}/k.yaml", "--set", "alpha_MI=abc"], "alpha_MI"),
        (["sim", "show", "{task}", "-o", "{tmp}/s.txt"], ".png"),
        (["learn", "{task}", "-o", "{tmp}/k.txt"], ".yaml"),
        (["bridge", "serve", "--sim", "{task}", "--port", "70000"], "--port"),
    ],
)
def test_bad_arguments_end_in_one_line(tmp_path, argv, expect):
    task = str(ROOT / "tasks" / "stack.yaml")
    refused([a.format(task=task, tmp=tmp_path) for a in argv], expect)


# ---- found in review ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        "name: 2001-13-45\n",
        "x: !!int abc\n",
        "x: !!float abc\n",
        "x: !!timestamp 2001-02-30\n",
        "x: " + "9" * 5000 + "\n",
    ],
)
def test_yaml_values_that_yaml_cannot_build_are_one_line(tmp_path, text):
    p = tmp_path / "t.yaml"
    p.write_text(text)
    refused(["check", p], f"{p}:1:", "cannot read this value")


def test_a_declared_codec_that_is_not_a_text_encoding(tmp_path):
    p = tmp_path / "t.xml"
    p.write_text('<?xml version="1.0" encoding="rot13"?>\n<root/>\n')
    refused(["check", p], f"{p}:1:", "not a text encoding")


def test_a_fifo_is_refused_not_read_forever(tmp_path):
    p = tmp_path / "t.yaml"
    os.mkfifo(p)
    refused(["check", p], "not a regular file")


def test_atomic_write_follows_links_and_keeps_modes(tmp_path):
    from sparta_bt.files import atomic_write

    target, link = tmp_path / "t.json", tmp_path / "l.json"
    target.write_text("old")
    target.chmod(0o600)
    link.symlink_to(target)
    atomic_write(link, "new")
    assert link.is_symlink() and target.read_text() == "new" and (target.stat().st_mode & 0o777) == 0o600


class _FailingBackend:
    """A simulated backend whose step raises ``error`` once simulated time passes ``after`` seconds."""

    def __init__(self, inner, error, after=0.5):
        self.inner, self.error, self.after = inner, error, after
        self.control_dt = inner.control_dt

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def step(self):
        if self.inner.time() > self.after:
            raise self.error
        self.inner.step()


@pytest.mark.parametrize(
    "error, reason",
    [
        (ValueError("bad goal"), "stopped by an error: ValueError: bad goal"),
        (KeyboardInterrupt(), "interrupted before the run ended"),
    ],
)
def test_a_run_stopped_by_an_error_says_so_in_its_report(tmp_path, error, reason):
    from sparta_bt.robot import load_robot
    from sparta_bt.run import run_task
    from sparta_bt.sim.backend import make_sim
    from sparta_bt.task import load_task

    task = load_task(ROOT / "tasks" / "stack.yaml")
    sim = make_sim(task, load_robot(task.robot_config), seed=3)
    try:
        with pytest.raises(type(error)):
            run_task(task, backend=_FailingBackend(sim, error), out_dir=tmp_path / "run")
    finally:
        sim.close()
    written = json.loads((tmp_path / "run" / "report.json").read_text())
    assert written["reason"] == reason and written["success"] is False
    assert written["sim_time_s"] > 0.5 and written["nodes"] == {}
    trace = [json.loads(line) for line in (tmp_path / "run" / "trace.jsonl").read_text().splitlines()]
    assert trace and trace[0]["status"] == "RUNNING"
