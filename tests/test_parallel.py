"""Episodes and sweeps at once: local processes and a real Dask cluster give the serial results; nothing is lost."""

import json
import os
import signal
import threading
import time

import pytest
from conftest import ROOT

from sparta_bt.run import learn_task, run_episodes
from sparta_bt.run.pool import Failed, run_all
from sparta_bt.task import load_task


def square(x):
    return x * x


def slow_square(x):
    time.sleep(1.5)
    return x * x


def die_once(job):
    """Kills its own process the first time it sees ``job`` (a marker file says it has), then answers."""
    x, marker = job
    if not os.path.exists(marker):
        open(marker, "w").close()
        os.kill(os.getpid(), signal.SIGKILL)
    return x * x


def die_always(x):
    os.kill(os.getpid(), signal.SIGKILL)


def refuse(x):
    raise ValueError(f"no {x}")


def test_the_pool_keeps_item_order_and_retries_a_dead_process_once(tmp_path):
    assert run_all(square, range(7), workers=3) == [x * x for x in range(7)]
    assert run_all(square, range(4), workers=1) == [0, 1, 4, 9]
    assert run_all(die_once, [(3, str(tmp_path / "m3")), (4, str(tmp_path / "m4"))], workers=2) == [9, 16]
    out = run_all(die_always, [1], workers=2)
    assert isinstance(out[0], Failed) and "died 2 times" in out[0].error
    out = run_all(refuse, [1, 2], workers=2)
    assert [o.error for o in out] == ["ValueError: no 1", "ValueError: no 2"]  # an error is reported, not retried


def test_a_worker_killed_mid_sweep_loses_nothing():
    """A worker process killed from outside while it runs: its item runs again and every result comes back."""
    import multiprocessing as mp

    results: list = []
    sweep = threading.Thread(target=lambda: results.extend(run_all(slow_square, range(4), workers=2)))
    sweep.start()
    deadline = time.time() + 30
    while time.time() < deadline and not mp.active_children():
        time.sleep(0.05)
    time.sleep(0.5)
    victim = mp.active_children()[0]
    os.kill(victim.pid, signal.SIGKILL)
    sweep.join(timeout=60)
    assert results == [0, 1, 4, 9]


def _comparable(reports):
    return [{k: v for k, v in r.to_dict().items() if k != "wall_time_s"} for r in reports]


@pytest.fixture(scope="module")
def stack():
    task = load_task(ROOT / "tasks" / "stack.yaml")
    return task, learn_task(task)


@pytest.fixture(scope="module")
def cluster():
    """A real Dask cluster on this machine: two worker processes of one thread each, on 127.0.0.1."""
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as c:
        yield c


def test_episodes_in_processes_and_on_a_dask_cluster_equal_the_serial_run(tmp_path, stack, cluster):
    task, skeleton = stack
    seeds = [5000, 5001]
    serial = run_episodes(task, seeds, tmp_path / "serial", skeleton=skeleton, workers=1)
    pooled = run_episodes(task, seeds, tmp_path / "pool", skeleton=skeleton, workers=2)
    dask = run_episodes(task, seeds, tmp_path / "dask", skeleton=skeleton, scheduler=cluster.scheduler_address)
    assert [r.seed for r in serial] == seeds and all(r.tree_status in ("success", "failure") for r in serial)
    assert _comparable(pooled) == _comparable(serial)
    assert _comparable(dask) == _comparable(serial)


def test_eval_run_streams_resumes_and_judges(tmp_path, capsys):
    """``eval-run --json`` writes each episode as it finishes; ``--resume`` runs only the missing seeds;
    ``--tree`` scores an edited tree; ``--min-success`` turns a low rate into exit code 1."""
    from sparta_bt.cli import main

    out = tmp_path / "sweep.json"
    args = ["eval-run", str(ROOT / "tasks" / "stack.yaml"), "--first-seed", "5000", "--runs", str(tmp_path / "r")]
    assert main([*args, "--episodes", "1", "--json", str(out), "--workers", "1"]) == 0
    first = json.loads(out.read_text())
    assert [e["seed"] for e in first["episodes"]] == [5000]
    assert main([*args, "--episodes", "2", "--json", str(out), "--resume", "--workers", "1"]) == 0
    both = json.loads(out.read_text())
    assert [e["seed"] for e in both["episodes"]] == [5000, 5001]
    assert both["episodes"][0] == first["episodes"][0]  # kept, not run again
    # --resume refuses a file it would lose episodes of, and leaves it as it is: another task's sweep, a shorter
    # sweep (seed 5001 would go), what is no sweep at all
    toast, bad = tmp_path / "toast.json", tmp_path / "bad.json"
    toast.write_text(json.dumps({**both, "task": "toast"}))
    bad.write_text('{"task": "stack", "episodes": [1, 2]}')
    capsys.readouterr()
    for f, n, says in [(toast, "2", "a sweep of task 'toast'"), (out, "1", "seeds 5001..5001"), (bad, "2", "expected")]:
        before = f.read_bytes()
        assert main([*args, "--episodes", n, "--json", str(f), "--resume", "--workers", "1"]) == 2
        err = capsys.readouterr().err
        assert says in err and str(f) in err and f.read_bytes() == before, err
    tree = tmp_path / "tree.xml"  # an edited tree that does nothing: every seed fails its predicates
    tree.write_text(
        '<root BTCPP_format="4" main_tree_to_execute="stack"><BehaviorTree ID="stack">'
        '<Sequence name="stack"><AlwaysSuccess name="nothing"/></Sequence></BehaviorTree></root>'
    )
    capsys.readouterr()
    code = main([*args, "--episodes", "1", "--tree", str(tree), "--workers", "1", "--min-success", "0.5"])
    printed = capsys.readouterr().out
    assert (
        code == 1 and "0/1 episodes achieved" in printed and "seed 5000: on(green_block, red_block) is false" in printed
    )
    # a sweep of one tree is not resumed with another: its episodes would be counted for the new tree
    before = out.read_bytes()
    assert main([*args, "--episodes", "2", "--tree", str(tree), "--json", str(out), "--resume", "--workers", "1"]) == 2
    assert "ran another tree" in capsys.readouterr().err and out.read_bytes() == before


def test_eval_in_processes_and_on_a_dask_cluster_equals_the_serial_run(tmp_path, cluster):
    from sparta_bt.cli import main

    sources = [str(ROOT / "tasks" / "stack.yaml"), str(ROOT / "tasks" / "stress" / "waypoint.yaml")]
    out = {}
    for mode, extra in [
        ("serial", ["--workers", "1"]),
        ("pool", ["--workers", "2"]),
        ("dask", ["--scheduler", cluster.scheduler_address]),
    ]:
        assert main(["eval", *sources, "--repeats", "2", "--json", str(tmp_path / f"{mode}.json"), *extra]) == 0
        out[mode] = json.loads((tmp_path / f"{mode}.json").read_text())
    assert out["pool"] == out["serial"] and out["dask"] == out["serial"]
    assert {t["task"] for t in out["serial"]["tasks"]} == {"stack", "stress_waypoint"}
    # an interrupted sweep: only the first job written; --resume keeps it (a marked copy) and runs the other
    first = out["serial"]["jobs"][0]
    first["model"]["structural_accuracy_by_n"]["8"] = -1.0
    part = tmp_path / "part.json"
    part.write_text(json.dumps({"jobs": [first]}))
    assert main(["eval", *sources, "--repeats", "2", "--json", str(part), "--resume", "--workers", "1"]) == 0
    resumed = json.loads(part.read_text())
    assert resumed["jobs"][0]["model"]["structural_accuracy_by_n"]["8"] == -1.0  # reused, not run again
    assert resumed["jobs"][1] == out["serial"]["jobs"][1]
    # a sweep of fewer sets would drop the other set's job from the file: refused, the file as it was
    before = part.read_bytes()
    assert main(["eval", sources[0], "--repeats", "2", "--json", str(part), "--resume", "--workers", "1"]) == 2
    assert part.read_bytes() == before
