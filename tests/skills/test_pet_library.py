"""The step library is defined once and shared: the grid pet runs exactly these step objects."""

import pathlib
import re

import embodied_pet
from embodied_pet.bodies.grid.body import GridBody
from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter
from embodied_pet.core.outcomes import Vector
from embodied_pet.core.trace import Trace
from embodied_pet.skills import pet
from embodied_pet.skills.movement import MovementStep, axis_signs


def test_the_processes_use_the_library_step_objects():
    hunger, play = pet.LIBRARY.make_processes()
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
    agent = Agent(body, pet.LIBRARY.make_processes(), Arbiter(pet.LIBRARY.policies, trace), trace)
    for _ in range(300):
        agent.tick()
    after = {s.name: (s.goal, s.anticipations) for s in (pet.S0, pet.S1, pet.S2, pet.S3, pet.S4)}
    assert before == after


def test_the_movement_step_composes_axes_by_the_signs_of_the_target():
    s3 = MovementStep()
    from embodied_pet.core.conditions import Condition
    compose = lambda v: [c.source for c in s3.compose(Condition("p8", v), {})]
    assert compose(Vector(1, 0)) == ["p3"]
    assert compose(Vector(-1, 1)) == ["p4", "p5"]
    assert compose(Vector(0.2, -1)) == ["p6"]  # within 22.5 degrees of -y
    assert axis_signs(Vector(0.5, -0.5)) == (1, -1)


# -- the movement step's detour policy ------------------------------------------------------
# ``_run`` plays the executor's part for one run of S3: begin (the goal the run gets), then
# either a clean end or the adaptation after the named axis primitive returned Result 0.

def _run(s3, memory, target, blocked=None):
    from embodied_pet.core.conditions import Condition
    from embodied_pet.core.outcomes import Result
    goal = s3.begin(Condition("p8", target), memory)
    if blocked is not None:
        s3.adapt(goal, Condition(blocked, Result(1)), memory)
    return goal.expected


def test_a_blocked_single_axis_is_replaced_by_the_side_the_target_leans_to():
    from embodied_pet.core.conditions import Condition
    from embodied_pet.core.outcomes import Result
    s3, memory = MovementStep(), {}
    goal = Condition("p8", Vector(1, -0.1))
    detail = s3.adapt(goal, Condition("p3", Result(1)), memory)
    assert "p6" in detail  # the target leans to -y
    side = s3.begin(goal, memory).expected
    assert side == Vector(0.0, -1.0)
    assert [c.source for c in s3.compose(Condition("p8", side), memory)] == ["p6"]


def test_detour_progress_counts_moves_facing_the_side_not_the_turning_run():
    s3, memory = MovementStep(detour_moves=2), {}
    south = Vector(0.05, -1)
    _run(s3, memory, south, blocked="p6")
    goals = [_run(s3, memory, south) for _ in range(5)]
    east = Vector(1.0, 0.0)
    # the turning run and two moves on the side, then the probe round the corner
    assert goals[:3] == [east, east, east]
    assert goals[3].x > 0 and goals[3].y < 0 and abs(goals[3].y) > abs(goals[3].x)
    assert goals[4] == goals[3]


def test_clean_probes_end_the_detour_and_a_blocked_probe_resumes_it_longer():
    s3, memory = MovementStep(detour_moves=1, probe_runs=2), {}
    south = Vector(0.05, -1)
    _run(s3, memory, south, blocked="p6")
    legs = []
    for _ in range(2):
        goals = []
        while True:
            goal = _run(s3, memory, south)
            if goal.y < 0:  # the probe
                break
            goals.append(goal)
        legs.append(len(goals))
        _run(s3, memory, south, blocked="p6")  # the probe: still blocked
    assert legs == [2, 3]  # the turning run + 1 move, then the turning run + 2 moves
    while _run(s3, memory, south).y == 0:
        pass
    assert _run(s3, memory, south).y < 0  # the second probe run
    assert _run(s3, memory, south) == south  # two clean probes: the detour is over
    assert memory["detour"] is None


def test_the_chosen_side_persists_for_the_activation():
    s3, memory = MovementStep(), {}
    _run(s3, memory, Vector(0.05, -1), blocked="p6")  # leans east
    memory["detour"] = None  # the detour ended
    _run(s3, memory, Vector(-0.05, -1), blocked="p6")  # now it leans west
    assert _run(s3, memory, Vector(-0.05, -1)) == Vector(1.0, 0.0)


def test_a_blocked_side_flips_once_then_the_agent_backs_away():
    s3, memory = MovementStep(detour_moves=1), {}
    south = Vector(0.05, -1)
    _run(s3, memory, south, blocked="p6")
    assert _run(s3, memory, south, blocked="p3") == Vector(1.0, 0.0)
    assert _run(s3, memory, south, blocked="p4") == Vector(-1.0, 0.0)
    assert _run(s3, memory, south) == Vector(0.0, 1.0)  # both sides blocked: back away


def test_a_diagonal_blocked_on_one_axis_follows_its_free_axis():
    s3, memory = MovementStep(), {}
    diagonal = Vector(0.6, -0.8)
    _run(s3, memory, diagonal, blocked="p6")
    assert _run(s3, memory, diagonal) == Vector(1.0, 0.0)


def test_a_diagonal_blocked_on_both_axes_follows_the_second_wall_away_from_the_first():
    s3, memory = MovementStep(), {}
    diagonal = Vector(0.6, -0.8)
    _run(s3, memory, diagonal, blocked="p6")  # heads east (p3) ...
    _run(s3, memory, diagonal, blocked="p3")  # ... blocked too: p3's wall, away from p6: north
    assert _run(s3, memory, Vector(1.0, 0.3)) == Vector(0.0, 1.0)


def test_a_target_pointing_away_from_the_obstacle_ends_the_detour():
    s3, memory = MovementStep(), {}
    _run(s3, memory, Vector(0.05, -1), blocked="p6")
    north = Vector(0.1, 1)
    assert _run(s3, memory, north) == north
    assert memory["detour"] is None


def test_a_stalled_diagonal_reports_its_larger_component_first():
    from embodied_pet.core.conditions import Condition
    s3 = MovementStep()
    compose = lambda v: [c.source for c in s3.compose(Condition("p8", v), {})]
    assert compose(Vector(-0.5, -0.8)) == ["p6", "p4"]
    assert compose(Vector(0.8, 0.5)) == ["p3", "p5"]


def test_the_grid_wall_layout_goes_round_the_wall_to_the_food():
    from embodied_pet import config, runner
    cfg = config.validate({**config.defaults(), "body": "grid", "ticks": 400,
                           "grid": {**config.defaults()["grid"], "layout": "wall",
                                    "initial_hunger": 0.75}})
    ep = runner.build(cfg)
    for _ in range(cfg["ticks"]):
        runner.step(ep)
    activity = ep.table.column("activity")
    assert "eating" in activity
    first = activity.index("eating")
    assert first < 30, f"the grid pet took {first} ticks to reach food round the wall"
