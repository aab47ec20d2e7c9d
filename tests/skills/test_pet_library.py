"""The step library is defined once and shared: the grid pet runs exactly these step objects."""

import pathlib
import re

import embodied_pet
from embodied_pet.bodies.grid.body import GridBody
from embodied_pet.core.agent import Agent
from embodied_pet.core.trace import Trace
from embodied_pet.skills import pet
from embodied_pet.skills.movement import MovementStep, axis_signs
from embodied_pet.core.outcomes import Vector


def test_the_processes_use_the_library_step_objects():
    hunger, play = pet.processes()
    assert hunger.path[0] is pet.S0 and play.path[0] is pet.S4
    assert pet.S2.child_for["p8"] is pet.S3 and pet.S4.child_for["p8"] is pet.S3
    assert [s.name for s in hunger.steps()] == ["S0", "S1", "S2", "S3"]


def test_no_step_is_defined_under_bodies():
    root = pathlib.Path(embodied_pet.__file__).parent / "bodies"
    pattern = re.compile(r"\b(Step|MovementStep)\(")
    offenders = [str(p) for p in root.rglob("*.py") if pattern.search(p.read_text())]
    assert offenders == []


def test_a_run_leaves_the_shared_steps_unchanged():
    before = {s.name: (s.goal, s.anticipations) for s in (pet.S0, pet.S1, pet.S2, pet.S3, pet.S4)}
    body = GridBody(seed=0)
    trace = Trace()
    agent = Agent(body, pet.processes(), pet.arbiter(trace), trace)
    for _ in range(300):
        agent.tick()
    after = {s.name: (s.goal, s.anticipations) for s in (pet.S0, pet.S1, pet.S2, pet.S3, pet.S4)}
    assert before == after


def test_the_movement_step_composes_axes_by_the_signs_of_the_target():
    s3 = MovementStep()
    from embodied_pet.core.conditions import Condition
    compose = lambda v: [c.source for c in s3.compose(Condition("p8", v), {})]  # noqa: E731
    assert compose(Vector(1, 0)) == ["p3"]
    assert compose(Vector(-1, 1)) == ["p4", "p5"]
    assert compose(Vector(0.2, -1)) == ["p6"]  # within 22.5 degrees of -y
    assert axis_signs(Vector(0.5, -0.5)) == (1, -1)


def test_a_blocked_single_axis_becomes_a_perpendicular_detour_for_the_next_runs():
    from embodied_pet.core.conditions import Condition
    from embodied_pet.core.outcomes import Result
    s3 = MovementStep(detour_moves=2)
    memory: dict = {}
    goal = Condition("p8", Vector(1, -0.1))
    detail = s3.adapt(goal, Condition("p3", Result(1)), memory)
    assert "p6" in detail  # the target leans to -y
    goals = [s3.begin(goal, memory).expected for _ in range(3)]
    assert goals == [Vector(0.0, -1.0), Vector(0.0, -1.0), Vector(1, -0.1)]
    assert [c.source for c in s3.compose(Condition("p8", goals[0]), memory)] == ["p6"]


def test_a_blocked_axis_of_a_diagonal_is_dropped_and_a_blocked_detour_turns_round():
    from embodied_pet.core.conditions import Condition
    from embodied_pet.core.outcomes import Result
    s3 = MovementStep(detour_moves=3)
    memory: dict = {}
    diagonal = Condition("p8", Vector(1, 1))
    s3.adapt(diagonal, Condition("p3", Result(1)), memory)
    assert s3.begin(diagonal, memory).expected == Vector(0.0, 1.0)
    memory = {}
    straight = Condition("p8", Vector(0, -1))
    s3.adapt(straight, Condition("p6", Result(1)), memory)
    detour = s3.begin(straight, memory)
    s3.adapt(detour, Condition(_sym(detour.expected), Result(1)), memory)
    turned = s3.begin(straight, memory).expected
    assert turned == Vector(-detour.expected.x, -detour.expected.y)


def _sym(v):
    from embodied_pet.skills.movement import AXIS_PRIMITIVES
    return AXIS_PRIMITIVES[(int(v.x), int(v.y))]
