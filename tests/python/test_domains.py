"""Domains: sizes, rejection counts, resolution overrides, progress, empty domains."""

import numpy as np
import pytest

import tenon
from conftest import SMALL_PAIR, run_cli


def test_every_variable_has_its_values_and_counts(small_pair, small_pair_domains):
    variables = small_pair_domains.variables
    assert [v.name for v in variables] == ["pick_plate/plate", "pick_rod/rod", "join/plate",
                                           "join/rod"]
    assert small_pair_domains.total_values == sum(len(v) for v in variables)
    for variable in variables:
        assert variable.size > 0
        assert variable.bases.shape == (variable.size, 3)
        assert variable.joints.shape == (variable.size, 5)  # the youBot's arm
        assert 0 < variable.grasps_represented <= variable.grasps
        rejected = variable.rejected
        rejections = (rejected["out_of_reach"] + rejected["self_collision"] + rejected["floor"]
                      + sum(rejected["obstacles"].values()) + sum(rejected["parts"].values())
                      + rejected["held_assembly"])
        assert variable.candidates == variable.size + rejections
    assert "rod_stand" in variables[1].rejected["obstacles"]


def test_sizes_match_the_cli(small_pair_domains):
    report = run_cli("domains", SMALL_PAIR).stdout
    for variable in small_pair_domains.variables:
        assert f"{variable.input} " in report
        assert f"{variable.size:7d} values" in report


def test_a_coarser_step_gives_fewer_values(small_pair, small_pair_domains):
    steps = small_pair.discretization
    coarse = small_pair.build_domains(base_yaw_step=2 * steps["base_yaw_step"], threads=1)
    assert coarse.discretization["base_yaw_step"] == 2 * steps["base_yaw_step"]
    assert coarse.total_values < small_pair_domains.total_values
    with pytest.raises(tenon.InputError, match="grasp_step must be a number more than zero"):
        small_pair.build_domains(grasp_step=0.0)


def test_the_thread_count_changes_nothing(small_pair, small_pair_domains):
    one = small_pair.build_domains(threads=1)
    for a, b in zip(one.variables, small_pair_domains.variables):
        np.testing.assert_array_equal(a.bases, b.bases)
        np.testing.assert_array_equal(a.joints, b.joints)


def test_progress_is_told_of_every_variable(small_pair):
    seen = []
    small_pair.build_domains(progress=lambda done, total: seen.append((done, total)))
    assert sorted(seen) == [(i, 4) for i in range(1, 5)]


def test_an_exception_in_progress_stops_and_propagates(small_pair):
    def fail(done, total):
        raise RuntimeError("from progress")

    with pytest.raises(RuntimeError, match="from progress"):
        small_pair.build_domains(progress=fail)


def out_of_reach(tmp_path):
    """small_pair with the join lifted 3 m above the floor, out of every robot's reach."""
    text = SMALL_PAIR.read_text().replace("pose: {xyz: [1.0, 0.0, 0.10]}",
                                          "pose: {xyz: [1.0, 0.0, 3.0]}")
    path = tmp_path / "out_of_reach.yaml"
    path.write_text(text)
    return path


def test_an_empty_domain_raises_infeasible_with_the_clis_message(tmp_path):
    path = out_of_reach(tmp_path)
    problem = tenon.load_problem(str(path))
    with pytest.raises(tenon.Infeasible) as raised:
        problem.build_domains()
    error = raised.value
    assert (error.operation, error.input) == ("join", "plate")
    assert "out of reach" in error.reason
    assert error.kind == "infeasible"
    assert f"tenon: infeasible: {error}\n" in run_cli("domains", path).stderr
    with pytest.raises(tenon.Infeasible):
        tenon.plan(problem)
