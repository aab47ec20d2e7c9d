"""The movement step S3 (paper: "exact composition of movement step changes according to the desired
heading, thus creating adaptation"): its sector hysteresis and its detour policy, kept in the
process's memory for the step across runs, as the executor runs it on the grid pet."""

import math

import pytest

from embodied_pet.bodies.grid.body import GridBody
from embodied_pet.bodies.grid.world import GridLayout
from embodied_pet.core.conditions import ASSIGNED, Condition
from embodied_pet.core.executor import Executor
from embodied_pet.core.outcomes import Result, Vector
from embodied_pet.core.trace import Trace
from embodied_pet.skills.movement import MovementStep, axis_signs

SECTORS = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]


def heading(deg):
    return Vector(math.cos(math.radians(deg)), math.sin(math.radians(deg)))


def sector_angle(signs):
    return math.degrees(math.atan2(signs[1], signs[0]))


def run(s3, memory, target, blocked=None):
    """One run of S3 as the executor makes it: begin, then a clean end or a blocked axis."""
    goal = s3.begin(Condition("p8", target), memory)
    detail = s3.adapt(goal, Condition(blocked, Result(1)), memory) if blocked else None
    return goal.expected, detail


def grid(**kwargs):
    lay = {"food": ((10, 1),), "toy_start": (18, 13), "agent_start": (10, 7), **kwargs}
    return GridBody(GridLayout(**lay))


def move_towards(executor, body, target, drive):
    return drive(executor.run(executor_s3(executor), Condition("p8", target)), body, max_ticks=5)


def executor_s3(executor):
    return executor.__dict__.setdefault("_s3", MovementStep())


# -- the composition: dead zone and sector hysteresis ---------------------------------------

@pytest.mark.parametrize("signs", SECTORS)
def test_a_target_within_the_hysteresis_of_the_last_sector_keeps_its_composition(signs):
    """Near a sector boundary the composition does not flip every move (22.5 + 5 degrees)."""
    centre = sector_angle(signs)
    for off in (-27, -24, 24, 27):
        assert axis_signs(heading(centre + off), previous=signs) == signs


@pytest.mark.parametrize("signs", SECTORS)
def test_a_target_beyond_the_hysteresis_gets_a_fresh_composition(signs):
    centre = sector_angle(signs)
    for off in (-30, -28, 28, 30):
        target = heading(centre + off)
        assert axis_signs(target, previous=signs) == axis_signs(target) != signs


def test_the_hysteresis_margin_is_configurable():
    assert axis_signs(heading(35), previous=(1, 0), hysteresis_deg=15) == (1, 0)
    assert axis_signs(heading(26), previous=(1, 0), hysteresis_deg=1) == (1, 1)


def test_a_stop_is_no_sector_to_hold_on_to():
    assert axis_signs(heading(10), previous=(0, 0)) == (1, 0)
    assert axis_signs(heading(100), previous=(0, 0)) == (0, 1)


def test_a_zero_target_means_no_movement_whatever_came_before():
    for previous in (None, (1, 0), (0, 1), (-1, -1)):
        assert axis_signs(Vector(0, 0), previous=previous) == (0, 0)


def test_a_target_within_22_5_degrees_of_an_axis_moves_along_it():
    assert axis_signs(heading(20)) == (1, 0)
    assert axis_signs(heading(-20)) == (1, 0)
    assert axis_signs(heading(70)) == (0, 1)
    assert axis_signs(heading(200)) == (-1, 0)
    assert axis_signs(heading(25)) == (1, 1)
    assert axis_signs(heading(-115)) == (-1, -1)
    assert axis_signs(Vector(3, 0)) == (1, 0) and axis_signs(Vector(0, -0.1)) == (0, -1)


def test_the_composition_keeps_its_sector_from_one_run_to_the_next(drive):
    """The hysteresis lives in the process's memory for S3: after a move along +x, a target 25
    degrees off +x still moves along +x, where a fresh activation moves diagonally."""
    body = grid()
    executor = Executor(body, Trace())
    move_towards(executor, body, Vector(1, 0), drive)
    assert body.cell == (11, 7)
    move_towards(executor, body, heading(25), drive)
    assert body.cell == (12, 7)
    executor.start_process("again")
    move_towards(executor, body, heading(25), drive)
    assert body.cell == (13, 8)


def test_a_diagonal_target_is_one_diagonal_movement(drive):
    body = grid()
    trace = Trace()
    executor = Executor(body, trace)
    done, ticks = move_towards(executor, body, Vector(-1, 1), drive)
    assert done is True and ticks == 1 and body.cell == (9, 8)


# -- the movement step's definition -----------------------------------------------------------

def test_the_movement_step_has_an_assigned_goal_on_the_agents_heading():
    s3 = MovementStep()
    assert s3.name == "S3" and s3.goal == Condition("p8", ASSIGNED)
    assert [c.source for c in s3.anticipations] == ["p3", "p4", "p5", "p6"]
    assert all(c.expected == Result(1) for c in s3.anticipations)
    assert s3.max_conflicts == 0  # a blocked movement goes straight back to the parent
    assert (s3.detour_moves, s3.probe_runs) == (1, 2)


def test_one_detour_move_and_one_probe_are_enough():
    s3 = MovementStep(detour_moves=1, probe_runs=1)
    assert (s3.detour_moves, s3.probe_runs) == (1, 1)


def test_the_tree_explains_the_movement_step_by_its_signs_rule():
    from embodied_pet.core.display import render_tree
    from embodied_pet.skills import pet
    tree = render_tree(pet.LIBRARY.make_processes()[0], pet.PRIMITIVES)
    line = next(line for line in tree.splitlines() if "S3  goal" in line)
    assert line.endswith("S3  goal p8 is ASSIGNED  (movement step: p3/p4 for the target's x sign, "
                         "p5/p6 for its y sign)")


@pytest.mark.parametrize("kwargs", [{"detour_moves": 0}, {"probe_runs": 0}])
def test_detours_need_at_least_one_move_and_one_probe(kwargs):
    with pytest.raises(ValueError, match=r"S3: detour_moves \(\d\) and probe_runs \(\d\) must be >= 1"):
        MovementStep(**kwargs)


def test_the_movement_step_needs_a_vector_goal():
    with pytest.raises(TypeError, match=r"S3: goal must be a Vector, got 0.5"):
        MovementStep().compose(Condition("p8", 0.5), {})
    with pytest.raises(TypeError, match=r"S9: goal must be a Vector"):
        MovementStep("S9").begin(Condition("p8", ASSIGNED), {})
    with pytest.raises(TypeError, match=r"S9: goal must be a Vector"):
        MovementStep("S9").adapt(Condition("p8", 1.0), Condition("p3", Result(1)), {})


# -- the detour, through the executor ---------------------------------------------------------

def test_a_blocked_axis_recomposes_the_step_and_the_next_run_gets_the_detour_as_its_goal(drive):
    """Fig. 2's idea on the movement step: the conflict (p6 returns 0) is isolated and the step
    recomposed; the next run's goal is reassigned from what the conflict taught."""
    body = grid(walls=((10, 6),))
    trace = Trace()
    executor = Executor(body, trace)
    done, _ = move_towards(executor, body, Vector(0.1, -1), drive)
    assert done is False and body.cell == (10, 7)
    recompose = next(e for e in trace.of_kind("adaptation") if e["action"] == "recompose")
    assert recompose["detail"] == "p6 blocked: recompose S3 as p3 instead of p6"
    done, _ = move_towards(executor, body, Vector(0.1, -1), drive)
    assert done is True and body.cell == (11, 7)
    reassign = next(e for e in trace.of_kind("adaptation") if e["action"] == "reassign_goal")
    assert reassign["detail"].startswith("S3 goal p8 is (0.1, -1) -> p8 is (1, 0)")


def test_the_detour_is_forgotten_when_the_process_starts_again(drive):
    body = grid(walls=((10, 6),))
    executor = Executor(body, Trace())
    move_towards(executor, body, Vector(0.1, -1), drive)
    executor.start_process("again")
    body.cell = (11, 7)
    done, _ = move_towards(executor, body, Vector(0, -1), drive)
    assert done is True and body.cell == (11, 6)


# -- the detour policy, run by run -------------------------------------------------------------

def test_the_recomposition_is_explained_in_the_trace_detail():
    s3 = MovementStep()
    assert run(s3, {}, Vector(0.6, -0.8), blocked="p6")[1] == \
        "p6 blocked: move along the free axis p3 only"
    assert run(s3, {}, Vector(-0.1, 1), blocked="p5")[1] == \
        "p5 blocked: recompose S3 as p4 instead of p5"


def test_a_target_that_does_not_lean_goes_round_on_the_positive_side():
    assert run(MovementStep(), {}, Vector(0, -1), blocked="p6")[1].endswith("as p3 instead of p6")
    assert run(MovementStep(), {}, Vector(-1, 0), blocked="p4")[1].endswith("as p5 instead of p4")


def test_a_target_beside_the_blocked_axis_is_followed_and_the_detour_kept():
    s3, memory = MovementStep(), {}
    run(s3, memory, Vector(0.05, -1), blocked="p6")
    east = Vector(1, 0.1)
    assert run(s3, memory, east)[0] == east
    assert memory["detour"] is not None
    assert run(s3, memory, Vector(0.05, -1))[0] == Vector(1.0, 0.0)


def test_the_probe_goes_round_the_corner_mainly_along_the_blocked_axis():
    s3, memory = MovementStep(detour_moves=1), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    goals = [run(s3, memory, south)[0] for _ in range(3)]
    assert goals == [Vector(1.0, 0.0), Vector(1.0, 0.0), Vector(0.8, -1.0)]


def test_a_blocked_axis_blocked_again_lengthens_the_leg_on_the_same_side():
    s3, memory = MovementStep(detour_moves=1), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    _, detail = run(s3, memory, south, blocked="p6")
    assert detail == "p6 still blocked: keep going round by p3 for 2 moves"
    assert memory["detour"]["side"] == "p3" and memory["detour"]["leg"] == 2


def test_the_leg_grows_to_at_most_eight_moves():
    s3, memory = MovementStep(detour_moves=1), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    details = [run(s3, memory, south, blocked="p6")[1] for _ in range(10)]
    assert details[6] == "p6 still blocked: keep going round by p3 for 8 moves"
    assert details[-1] == details[6]


def test_clean_runs_off_the_side_do_not_count_as_progress():
    """Progress counts runs that start facing the side and end clean: a blocked side move resets it."""
    s3, memory = MovementStep(detour_moves=2), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    run(s3, memory, south)  # turns east
    run(s3, memory, south)  # first move east
    assert memory["detour"]["streak"] == 1
    run(s3, memory, Vector(1, 0.2))  # a target that does not push into p6: the side is not used
    assert run(s3, memory, south)[0] == Vector(1.0, 0.0)
    assert memory["detour"]["streak"] == 0


def test_the_other_side_gets_a_first_leg_long_enough_to_pass_where_the_first_was_tried():
    s3, memory = MovementStep(detour_moves=1), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    for _ in range(2):  # the turning run and one move east, then the probe
        run(s3, memory, south)
    run(s3, memory, south, blocked="p6")  # the probe is blocked: a leg of 2
    for _ in range(2):
        run(s3, memory, south)
    goal = s3.begin(Condition("p8", south), memory)  # the third run east is blocked
    travelled = memory["detour"]["travelled"]
    assert travelled == 2
    detail = s3.adapt(goal, Condition("p3", Result(1)), memory)
    assert detail == "p3 blocked too: go round the other side, p4 instead of p6"
    assert memory["detour"]["leg"] == travelled + 1
    goals = [run(s3, memory, south)[0] for _ in range(travelled + 3)]
    assert goals[:travelled + 2] == [Vector(-1.0, 0.0)] * (travelled + 2)
    assert goals[-1] == Vector(-0.8, -1.0)  # the probe on the other side


def test_after_backing_away_for_a_leg_the_detour_ends():
    s3, memory = MovementStep(detour_moves=1), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    run(s3, memory, south, blocked="p3")
    _, detail = run(s3, memory, south, blocked="p4")
    assert detail == "both sides of p6 blocked: back away by p5 for 1 moves"
    goals = [run(s3, memory, south)[0] for _ in range(3)]
    assert goals == [Vector(0.0, 1.0), Vector(0.0, 1.0), south]
    assert memory["detour"] is None


def test_a_block_while_backing_away_starts_afresh():
    s3, memory = MovementStep(detour_moves=1), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    run(s3, memory, south, blocked="p3")
    run(s3, memory, south, blocked="p4")
    _, detail = run(s3, memory, south, blocked="p5")
    assert detail == "p5 blocked while backing away from p6: start afresh"
    assert memory["detour"] is None
    assert run(s3, memory, south)[0] == south


def test_a_diagonal_blocked_on_both_axes_explains_the_wall_it_follows():
    s3, memory = MovementStep(), {}
    diagonal = Vector(0.6, -0.8)
    run(s3, memory, diagonal, blocked="p6")
    _, detail = run(s3, memory, diagonal, blocked="p3")
    assert detail == "p3 blocked too: follow p3's obstacle by p5, away from p6"
    assert memory["detour"]["blocked"] == "p3" and memory["detour"]["side"] == "p5"


def test_a_clean_run_and_a_blocked_run_are_told_apart_by_the_next_run():
    s3, memory = MovementStep(), {}
    run(s3, memory, Vector(1, 0))
    assert memory["clean"] is True and memory["used"] == Vector(1, 0)
    run(s3, memory, Vector(1, 0), blocked="p3")
    assert memory["clean"] is False
    run(s3, memory, Vector(1, 0))
    assert memory["clean"] is True


def test_the_probe_round_a_blocked_x_axis_leans_to_the_side():
    s3, memory = MovementStep(detour_moves=1), {}
    east = Vector(1, 0.05)
    run(s3, memory, east, blocked="p3")  # leans north: go round by p5
    goals = [run(s3, memory, east)[0] for _ in range(3)]
    assert goals == [Vector(0.0, 1.0), Vector(0.0, 1.0), Vector(1.0, 0.8)]


def test_only_clean_runs_on_the_probe_heading_count_towards_ending_the_detour():
    s3, memory = MovementStep(detour_moves=1, probe_runs=2), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    while run(s3, memory, south)[0].y == 0:  # the side leg, up to the first probe run
        pass
    aside = Vector(1, 0.2)  # a run that does not push into p6 uses its own target
    assert run(s3, memory, aside)[0] == aside
    probe = Vector(0.8, -1.0)
    assert run(s3, memory, south)[0] == probe  # the run aside did not count as a probe
    assert run(s3, memory, south)[0] == probe
    assert run(s3, memory, south)[0] == south


def _run_until_heading_south(s3: MovementStep, memory: dict, target: Vector) -> Vector:
    """Runs S3 towards ``target`` until it assigns a goal heading south (the probe); returns it."""
    while True:
        goal, _ = run(s3, memory, target)
        if goal.y < 0:
            return goal


def test_a_probe_blocked_on_its_side_component_resumes_the_detour_on_the_same_side():
    s3, memory = MovementStep(detour_moves=1), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    goal = _run_until_heading_south(s3, memory, south)
    detail = s3.adapt(Condition("p8", goal), Condition("p3", Result(1)), memory)
    assert detail == "p6 still blocked: keep going round by p3 for 2 moves"
    assert memory["detour"]["side"] == "p3"


def test_the_wall_followed_from_a_blocked_diagonal_is_gone_round_by_the_other_side_when_blocked():
    s3, memory = MovementStep(), {}
    diagonal = Vector(0.6, -0.8)
    run(s3, memory, diagonal, blocked="p6")
    run(s3, memory, diagonal, blocked="p3")  # follow p3's wall by p5
    _, detail = run(s3, memory, diagonal, blocked="p5")
    assert detail == "p5 blocked too: go round the other side, p6 instead of p3"


def test_the_other_side_is_kept_for_the_blocked_axis_for_the_activation():
    s3, memory = MovementStep(), {}
    south = Vector(0.05, -1)  # leans east
    run(s3, memory, south, blocked="p6")
    run(s3, memory, south, blocked="p3")  # east blocked too: west
    run(s3, memory, Vector(0, 1))  # the target turns away: the detour ends
    assert memory["detour"] is None
    _, detail = run(s3, memory, south, blocked="p6")
    assert detail == "p6 blocked: recompose S3 as p4 instead of p6"


def test_the_side_a_followed_wall_was_gone_round_by_is_kept_for_that_axis():
    s3, memory = MovementStep(), {}
    run(s3, memory, Vector(0.6, -0.8), blocked="p6")
    run(s3, memory, Vector(0.6, -0.8), blocked="p3")  # follow p3's wall by p5
    run(s3, memory, Vector(-1, 0))  # the target turns away from p3: the detour ends
    assert memory["detour"] is None
    _, detail = run(s3, memory, Vector(1, -0.1), blocked="p3")  # leans south, but p5 is kept
    assert detail == "p3 blocked: recompose S3 as p5 instead of p3"


def test_a_blocked_probe_on_the_other_side_starts_its_legs_again_from_detour_moves():
    s3, memory = MovementStep(detour_moves=1), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    run(s3, memory, south, blocked="p6")  # the leg grows to 2
    run(s3, memory, south, blocked="p3")  # east blocked: west, growth starts afresh
    goal = _run_until_heading_south(s3, memory, south)
    detail = s3.adapt(Condition("p8", goal), Condition("p6", Result(1)), memory)
    assert detail == "p6 still blocked: keep going round by p4 for 2 moves"


def test_backing_away_lasts_detour_moves_however_long_the_last_leg_was():
    s3, memory = MovementStep(detour_moves=2), {}
    south = Vector(0.05, -1)
    run(s3, memory, south, blocked="p6")
    for _ in range(2):
        run(s3, memory, south)  # east: the turning run and a move
    goal = s3.begin(Condition("p8", south), memory)
    s3.adapt(goal, Condition("p3", Result(1)), memory)  # east blocked: a long leg west
    assert memory["detour"]["leg"] > 2
    run(s3, memory, south, blocked="p4")  # west blocked at once: back away
    goals = [run(s3, memory, south)[0] for _ in range(4)]
    assert goals == [Vector(0.0, 1.0)] * 3 + [south]  # the turning run and two moves back


def test_a_followed_wall_is_always_gone_round_away_from_the_first_blocked_axis():
    """Module docstring: a diagonal whose other component is blocked too follows the second
    blocked axis's wall, away from the first; here p3 was blocked once before, leaning south."""
    s3, memory = MovementStep(), {}
    run(s3, memory, Vector(1, -0.1), blocked="p3")  # remembers p6 as p3's side
    run(s3, memory, Vector(-1, 0))  # the detour ends
    run(s3, memory, Vector(0.6, -0.8), blocked="p6")
    _, detail = run(s3, memory, Vector(0.6, -0.8), blocked="p3")
    assert detail == "p3 blocked too: follow p3's obstacle by p5, away from p6"
