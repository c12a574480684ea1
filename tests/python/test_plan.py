"""Planning small problems, plans as JSON, validation, options."""

import json

import pytest

import tenon
from conftest import SMALL_PAIR, run_cli


@pytest.fixture(scope="module")
def small_plan(small_pair, small_pair_domains):
    return tenon.plan(small_pair, domains=small_pair_domains, seed=3, local_search="complete")


def test_plans_the_small_pair_to_its_proven_optimum(small_pair, small_plan):
    # The plate and the rod cannot both be held on to: one regrasp is the optimum.
    assert (small_plan.regrasps, small_plan.transfers, small_plan.potential_transfers) == (1, 1, 2)
    assert small_plan.optimal and small_plan.stopped_by == "completed"
    assert small_plan.planner == "anytime" and small_plan.seed == 3
    assert [op.name for op in small_plan.operations] == [op.name for op in small_pair.operations]
    assert small_plan.bases.shape == (4, 3) and small_plan.joints.shape == (4, 5)
    assert small_plan.bases[2].tolist() == small_plan.operations[2].inputs[0].base
    assert sorted(pair.transfer for pair in small_plan.pairs) == [False, True]
    assert small_plan.trace[-1].regrasps == 1
    assert tenon.validate(small_pair, small_plan) == []


def test_every_planner_of_the_registry_plans(small_pair, small_pair_domains):
    for info in tenon.planners():
        plan = tenon.plan(small_pair, info.name, domains=small_pair_domains, target_regrasps=0)
        assert plan.planner == info.name
        assert tenon.validate(small_pair, plan) == []


def test_json_round_trip_keeps_the_plan(small_plan):
    text = small_plan.to_json()
    again = tenon.Plan.from_json(text)
    # Numbers come back up to rounding (a quaternion from its rotation matrix); a second round
    # trip is exact.
    assert tenon.Plan.from_json(again.to_json()).to_json() == again.to_json()
    assert json.loads(text).keys() == again.to_dict().keys()
    assert (again.regrasps, again.transfers, again.optimal) == (1, 1, True)
    assert again.options == small_plan.options
    assert tenon.Plan.from_dict(again.to_dict()).to_json() == again.to_json()


def test_write_and_read(small_plan, tmp_path):
    path = tmp_path / "plan.json"
    small_plan.write(str(path))
    assert tenon.Plan.read(str(path)).to_json() == tenon.Plan.from_json(small_plan.to_json()).to_json()
    assert run_cli("validate", SMALL_PAIR, path).returncode == 0


def test_a_corrupted_plan_has_violations(small_pair, small_plan):
    document = small_plan.to_dict()
    robot = document["operations"][2]["inputs"][0]["configuration"]
    robot["base"]["x"] += 0.5  # the gripper leaves its grasp
    document["transfers"] += 1  # and the count is wrong
    violations = tenon.validate(small_pair, tenon.Plan.from_dict(document))
    kinds = {v.kind for v in violations}
    assert "gripper_pose" in kinds and "count" in kinds
    assert any(v.operation == "join" and v.input == "plate" for v in violations)


def test_a_bad_plan_text_is_an_input_error():
    with pytest.raises(tenon.InputError, match="plan.json"):
        tenon.Plan.from_json("{}", "plan.json")


def test_options_are_checked_as_the_cli_checks_them(small_pair, small_pair_domains):
    with pytest.raises(tenon.InputError, match="option min_conflicts_walk: must be at most 1"):
        tenon.plan(small_pair, domains=small_pair_domains, min_conflicts_walk=2.0)
    with pytest.raises(tenon.InputError, match="planner"):
        tenon.plan(small_pair, "no_such_planner", domains=small_pair_domains)
    with pytest.raises(TypeError, match="no_such_option"):
        tenon.plan(small_pair, domains=small_pair_domains, no_such_option=1)
    with pytest.raises(TypeError, match="label_arc_consistency"):
        tenon.plan(small_pair, domains=small_pair_domains, label_arc_consistency=3)


def test_every_option_is_a_keyword_and_recorded(small_pair, small_pair_domains):
    names = {p.name for p in tenon.parameters()}
    assert {"planner", "time_limit", "seed", "target_regrasps", "local_search"} <= names
    assert all(p.name in tenon.plan.__doc__ for p in tenon.parameters() if p.name != "planner")
    options = {p.name: p.default for p in tenon.parameters() if p.name != "planner"}
    options.update(target_regrasps=0, label_arc_consistency=True, local_search="complete")
    plan = tenon.plan(small_pair, domains=small_pair_domains, **options)
    assert plan.options["label_arc_consistency"] == "on"
    assert plan.options["local_search"] == "complete"
    again = tenon.plan(small_pair, domains=small_pair_domains, options_from=plan)
    assert again.options == plan.options


def test_a_stop_before_any_plan_raises_stopped(small_pair, small_pair_domains):
    with pytest.raises(tenon.Stopped, match="before any plan was found"):
        tenon.plan(small_pair, domains=small_pair_domains, stop=lambda: True,
                   on_improvement=lambda point: False, time_limit=1e-9)


def test_domains_of_another_problem_are_refused(small_pair_domains):
    with pytest.raises(tenon.InputError, match="another problem"):
        tenon.plan(tenon.generate("stairs", 1), domains=small_pair_domains)


def test_an_exception_in_on_improvement_stops_and_propagates(small_pair, small_pair_domains):
    def fail(point):
        raise ValueError("from on_improvement")

    with pytest.raises(ValueError, match="from on_improvement"):
        tenon.plan(small_pair, domains=small_pair_domains, on_improvement=fail)
