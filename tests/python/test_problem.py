"""Loading problems, reading them, and the errors that bad input raises."""

import numpy as np
import pytest

import tenon
from conftest import CHAIR, SMALL_PAIR, run_cli


def test_load_problem_reads_the_chair(chair):
    assert chair.name == "chair"
    assert len(chair.operations) == 11
    assert len(chair.sequential_pairs) == 10
    assert chair.robot_model == "youbot" and chair.robot_count == 4
    assert "wall" in chair.obstacles
    assert repr(chair).startswith("<tenon.Problem 'chair'")


def test_operations_name_their_inputs_and_output(small_pair):
    join = small_pair.operations[-1]
    assert (join.name, join.inputs, join.output) == ("join", ["plate", "rod"], "tee")
    assert join.pose.shape == (4, 4)
    np.testing.assert_allclose(join.pose[:3, 3], [1.0, 0.0, 0.10])
    np.testing.assert_allclose(join.input_poses[1][:3, 3], [0, 0.015, 0.20])
    assert join.location.endswith(":20:5")


def test_parts_assemblies_and_pairs(small_pair):
    assert [p.name for p in small_pair.parts] == ["plate", "rod"]
    assert all(len(p.grasps) > 0 and p.grasps[0].pose.shape == (4, 4) for p in small_pair.parts)
    tee = next(a for a in small_pair.assemblies if a.name == "tee")
    assert sorted(tee.parts) == ["plate", "rod"]
    assert tee.producer == "join" and tee.consumer is None
    pairs = [(p.producer, p.consumer, p.assembly) for p in small_pair.sequential_pairs]
    assert pairs == [("pick_plate", "join", "plate"), ("pick_rod", "join", "rod")]


def test_from_yaml_reads_the_same_problem_as_the_file(small_pair):
    again = tenon.Problem.from_yaml(SMALL_PAIR.read_text(), str(SMALL_PAIR))
    assert again.to_yaml() == small_pair.to_yaml()
    assert again.discretization == small_pair.discretization


def test_generate_makes_the_papers_instances():
    stairs = tenon.generate("stairs", 4)
    assert stairs.name == "stairs-4"
    assert len(stairs.sequential_pairs) == 12  # 3N potential transfers
    assert tenon.generate_yaml("stairs", 4).endswith(stairs.to_yaml())
    with pytest.raises(tenon.InputError, match="stairs"):
        tenon.generate("pyramid", 3)


def test_input_error_carries_file_line_and_column(tmp_path):
    text = SMALL_PAIR.read_text().replace("pick: rod", "pick: no_such_part")
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(tenon.InputError) as raised:
        tenon.load_problem(str(path))
    error = raised.value
    assert (error.file, error.line, error.column) == (str(path), 19, 28)
    assert "unknown part 'no_such_part'" in error.message
    assert str(error) == f"{path}:19:28: {error.message}"
    assert isinstance(error, tenon.Error) and isinstance(error, ValueError)
    assert error.kind == "input"
    # The CLI prints the same message.
    assert f"tenon: error: {error}\n" in run_cli("domains", path).stderr


def test_from_yaml_names_the_text_in_errors():
    with pytest.raises(tenon.InputError) as raised:
        tenon.Problem.from_yaml("tenon: 1\nname: [\n", "inline.yaml")
    assert raised.value.file == "inline.yaml"
    assert "YAML syntax error" in str(raised.value)


def test_a_missing_file_is_an_input_error():
    with pytest.raises(tenon.InputError, match="no_such_file.yaml"):
        tenon.load_problem("no_such_file.yaml")


def test_every_class_and_function_is_in_the_stub_and_documented():
    stub = (CHAIR.parents[1] / "src" / "python" / "tenon.pyi").read_text()
    public = [name for name in dir(tenon) if not name.startswith("_")]
    for name in public:
        assert f"class {name}" in stub or f"def {name}(" in stub, name
        assert getattr(tenon, name).__doc__, name
