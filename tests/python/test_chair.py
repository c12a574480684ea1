"""The chair (slow: its domains take seconds): the optimum, equality with the CLI, stopping a
search from Python and by Ctrl-C."""

import json
import os
import signal
import threading

import pytest

import tenon
from conftest import CHAIR, run_cli

pytestmark = pytest.mark.slow

# A search that runs until something stops it: the chair's optimum is one regrasp, so a target of
# zero is never reached, and min-conflicts does not give up for a very long time. The time limit
# is only a net.
ENDLESS = dict(target_regrasps=0, min_conflicts_passes=10**9, time_limit=600)


def comparable(document):
    """A plan file's content without its timings, which are not behaviour."""
    document = dict(document)
    del document["seconds"]
    document["trace"] = [{k: v for k, v in point.items() if k != "t"}
                         for point in document["trace"]]
    return document


def test_plans_the_chair_to_its_proven_optimum(chair, chair_domains):
    plan = tenon.plan(chair, domains=chair_domains, seed=1, local_search="decomposed")
    assert (plan.regrasps, plan.transfers, plan.potential_transfers) == (1, 9, 10)
    assert plan.optimal and plan.stopped_by == "completed"
    assert tenon.validate(chair, plan) == []


@pytest.mark.parametrize("seed, options, flags", [
    (1, {"target_regrasps": 1}, ["--target-regrasps", "1"]),
    (2, {"target_regrasps": 1, "local_search": "decomposed"},
     ["--target-regrasps", "1", "--local-search", "decomposed"]),
])
def test_the_same_plan_as_the_cli(chair, chair_domains, tmp_path, seed, options, flags):
    out = tmp_path / "cli.json"
    cli = run_cli("plan", CHAIR, "--seed", seed, *flags, "--quiet", "--out", out)
    assert cli.returncode == 0, cli.stderr
    plan = tenon.plan(chair, domains=chair_domains, seed=seed, **options)
    assert comparable(plan.to_dict()) == comparable(json.loads(out.read_text()))


def test_on_improvement_returning_false_stops_the_search(chair, chair_domains):
    seen = []

    def on_improvement(point):
        seen.append(point.regrasps)
        return point.regrasps > 5

    plan = tenon.plan(chair, domains=chair_domains, on_improvement=on_improvement, **ENDLESS)
    assert plan.stopped_by == "interrupt"
    assert seen[0] == 10 and plan.regrasps <= 5
    assert [point.regrasps for point in plan.trace] == seen
    assert tenon.validate(chair, plan) == []


def test_a_stop_callable_stops_the_search(chair, chair_domains):
    best = []
    plan = tenon.plan(chair, domains=chair_domains, on_improvement=lambda p: best.append(p),
                      stop=lambda: bool(best) and best[-1].regrasps <= 1, **ENDLESS)
    assert plan.stopped_by == "interrupt" and plan.regrasps == 1
    assert tenon.validate(chair, plan) == []


def interrupt_soon(seconds=0.2):
    """SIGINT to this process from another thread after a short delay, as Ctrl-C sends it."""
    threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT)).start()


def test_ctrl_c_stops_the_search_and_returns_the_best_plan(chair, chair_domains):
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    asked = []

    def on_improvement(point):
        if point.regrasps <= 1 and not asked:
            asked.append(point)
            interrupt_soon()

    plan = tenon.plan(chair, domains=chair_domains, on_improvement=on_improvement, **ENDLESS)
    assert asked, "the search never reached one regrasp"
    assert plan.stopped_by == "interrupt" and plan.regrasps == 1
    assert tenon.validate(chair, plan) == []


def test_ctrl_c_before_any_plan_raises_keyboard_interrupt(chair, chair_domains):
    # The naive planner with the paper's plain forward checking finds no plan on the chair for
    # minutes (docs/results.md).
    interrupt_soon(0.5)
    with pytest.raises(KeyboardInterrupt):
        tenon.plan(chair, "naive", domains=chair_domains, time_limit=600)


def test_the_example_script_plans_and_plots(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "traces.png"
    script = CHAIR.parents[0] / "python" / "plan_chair.py"
    done = subprocess.run([sys.executable, str(script), "--problem", str(CHAIR), "--seeds", "1",
                           "--out", str(out)], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert "seed 1: 1 regrasps" in done.stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
