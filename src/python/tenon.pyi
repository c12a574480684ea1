"""Type stub of the tenon module (src/python): multi-robot grasp planning for sequential assembly."""

from typing import Any, Callable, Optional

import numpy as np
import numpy.typing as npt

__version__: str

FloatArray = npt.NDArray[np.float64]

class Error(RuntimeError):
    """Base of every error tenon raises."""
    kind: str

class InputError(Error, ValueError):
    """A problem file, plan or option that makes no sense."""
    file: str
    line: int
    column: int
    message: str

class Infeasible(Error):
    """No solution at this discretization; where, when known, and why."""
    operation: Optional[str]
    input: Optional[str]
    reason: str

class InvalidPlan(Error): ...
class Stopped(Error): ...
class IoError(Error, OSError): ...

class Operation:
    name: str
    inputs: list[str]
    input_poses: list[FloatArray]
    output: str
    pose: FloatArray
    location: str

class Grasp:
    pose: FloatArray
    width: float
    explicit: bool

class Part:
    name: str
    grasps: list[Grasp]
    location: str

class Assembly:
    name: str
    parts: list[str]
    producer: Optional[str]
    consumer: Optional[str]

class SequentialPair:
    producer: str
    consumer: str
    assembly: str

class Variable:
    operation: str
    input: str
    name: str
    size: int
    grasps_represented: int
    grasps: int
    candidates: int
    rejected: dict[str, Any]
    summary: str
    bases: FloatArray
    joints: FloatArray
    def __len__(self) -> int: ...

class Domains:
    variables: list[Variable]
    total_values: int
    discretization: dict[str, float]
    def __len__(self) -> int: ...

class Problem:
    name: str
    source_file: str
    operations: list[Operation]
    parts: list[Part]
    assemblies: list[Assembly]
    sequential_pairs: list[SequentialPair]
    robot_model: str
    robot_count: int
    obstacles: list[str]
    floor_height: float
    discretization: dict[str, float]
    @staticmethod
    def from_yaml(text: str, name: str = "<string>") -> Problem: ...
    def to_yaml(self) -> str: ...
    def build_domains(
        self,
        *,
        base_distance_step: Optional[float] = None,
        base_yaw_step: Optional[float] = None,
        grasp_step: Optional[float] = None,
        max_base_poses_per_grasp: int = 400,
        threads: int = 0,
        progress: Optional[Callable[[int, int], Any]] = None,
    ) -> Domains: ...

class TracePoint:
    seconds: float
    regrasps: int
    transfers_imposed: int

class PlannedInput:
    assembly: str
    part: str
    grasp_index: int
    grasp_pose: FloatArray
    base: list[float]
    joints: list[float]
    gripper_opening: float

class PlannedOperation:
    name: str
    inputs: list[PlannedInput]

class PlannedPair:
    producer: str
    consumer: str
    assembly: str
    transfer: bool
    via_input: Optional[str]

class Plan:
    problem_name: str
    problem_file: str
    problem_sha256: str
    planner: str
    seed: int
    options: dict[str, str]
    operations: list[PlannedOperation]
    pairs: list[PlannedPair]
    regrasps: int
    transfers: int
    potential_transfers: int
    optimal: bool
    stopped_by: str
    trace: list[TracePoint]
    seconds: float
    bases: FloatArray
    joints: FloatArray
    def to_json(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def write(self, path: str) -> None: ...
    @staticmethod
    def from_json(text: str, name: str = "<string>") -> Plan: ...
    @staticmethod
    def from_dict(dict: dict[str, Any], name: str = "<dict>") -> Plan: ...
    @staticmethod
    def read(path: str) -> Plan: ...

class Violation:
    kind: str
    operation: str
    input: str
    message: str

class Parameter:
    name: str
    type: str
    help: str
    choices: list[str]
    minimum: Optional[float]
    minimum_excluded: bool
    maximum: Optional[float]
    can_be_off: bool
    run_level: bool
    default: Any
    flag: str
    planners: list[str]
    def value(self, text: str) -> Any: ...

class PlannerInfo:
    name: str
    help: str
    anytime: bool
    parameters: list[str]

def load_problem(path: str) -> Problem: ...
def generate(kind: str, size: int) -> Problem: ...
def generate_yaml(kind: str, size: int) -> str: ...
def planners() -> list[PlannerInfo]: ...
def parameters() -> list[Parameter]: ...
def plan(
    problem: Problem,
    planner: Optional[str] = None,
    *,
    domains: Optional[Domains] = None,
    threads: int = 0,
    on_improvement: Optional[Callable[[TracePoint], Optional[bool]]] = None,
    stop: Optional[Callable[[], bool]] = None,
    options_from: Optional[Plan] = None,
    time_limit: float = 60.0,
    seed: int = 1,
    target_regrasps: Optional[int] = None,
    regrasp_cost: Optional[float] = None,
    **options: Any,
) -> Plan:
    """Every option of tenon.parameters() is a keyword; help(tenon.plan) lists them."""
def validate(problem: Problem, plan: Plan) -> list[Violation]: ...
