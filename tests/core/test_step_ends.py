"""How a step run ends (done, failed, preempted) and what a re-run of a completed path is.

The rules are in ``core/executor.py`` and ``core/process.py``; per-step success rates and
ticks-to-goal are computed from these events, so each rule is specified here with a scripted body.
"""

from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter, TriggerPolicy
from embodied_pet.core.conditions import ANYTHING, Condition, Matches
from embodied_pet.core.outcomes import Amplitude, Result
from embodied_pet.core.process import Process
from embodied_pet.core.steps import Step
from embodied_pet.core.trace import Trace

from helpers import mover

OK = Result(1)


def chase() -> Step:
    """Goal: the need 'fun' at 0; each iteration heads for s_vec (the movement step M)."""
    return Step("C", goal=Condition("fun", 0.0),
                anticipations=(Condition("s_vec", ANYTHING), Condition("s_dir", Matches("s_vec"))),
                children=(mover(),))


def wait_for_fun() -> Step:
    """Goal: the need 'fun' at 0; it only waits (a sensor anticipation that holds)."""
    return Step("W", goal=Condition("fun", 0.0),
                anticipations=(Condition("s_amp", Amplitude(0.0)),))


def agent_for(body, path, off_at=0.0, other=None):
    """An agent with process 'fun' (need 'fun', on above 0.5, off at ``off_at``) and,
    optionally, a higher-priority process 'chore' (need 'duty', on above 0.5)."""
    trace = Trace()
    policies = [TriggerPolicy("fun", "fun", on_above=0.5, off_at=off_at)]
    processes = [Process("fun", "fun", path)]
    if other is not None:
        policies.insert(0, TriggerPolicy("chore", "duty", on_above=0.5))
        processes.append(Process("chore", "duty", other))
    body.values.update({"fun": 0.9, "duty": 0.0})
    return Agent(body, processes, Arbiter(policies, trace), trace), trace


def test_a_goal_reached_as_the_arbiter_switches_the_process_off_is_done(body):
    """An emerging need goal (fun -> 0) is met just as the arbiter satisfies the process: done."""
    agent, trace = agent_for(body, (wait_for_fun(),))

    def fall(b, moved):
        b.values["fun"] = round(max(0.0, b.values["fun"] - 0.3), 6)

    body.on_tick = fall
    for _ in range(6):
        agent.tick()
    (end,) = [e for e in trace.events if e["kind"] in ("step_done", "step_preempted")]
    assert end["kind"] == "step_done" and end["stopped"] == "satisfied"
    assert end["ticks"] == 3  # entered at tick 0, fun 0.9 -> 0.6 -> 0.3 -> 0.0, off at tick 3


def test_a_process_switched_off_before_its_goal_holds_preempts_its_steps(body):
    """The arbiter switches 'fun' off at 0.2 while the step's goal is fun -> 0: preempted."""
    agent, trace = agent_for(body, (wait_for_fun(),), off_at=0.2)
    body.on_tick = lambda b, moved: b.values.update(fun=round(b.values["fun"] - 0.35, 6))
    for _ in range(4):
        agent.tick()
    (end,) = [e for e in trace.events if e["kind"] in ("step_done", "step_preempted")]
    assert end["kind"] == "step_preempted" and end["reason"] == "satisfied" and end["ticks"] == 2


def test_a_run_waiting_for_its_movement_is_preempted_and_so_is_its_parent(body):
    """A higher-priority process preempts mid-movement: the movement's Results are unknown, so
    the movement step is preempted even if its goal happens to hold; the parent's goal does not
    hold, so it is preempted too, innermost first, with the arbiter's reason."""
    body.values["s_dir"] = body.values["s_vec"]  # M's goal would hold: it is still preempted
    agent, trace = agent_for(body, (chase(),), other=(wait_for_fun(),))
    agent.tick()  # fun starts; C runs M, which initiates m_a
    body.values["duty"] = 0.9
    agent.tick()  # chore preempts fun
    preempted = [(e["step"], e["reason"]) for e in trace.events if e["kind"] == "step_preempted"]
    assert preempted == [("M", "preempted"), ("C", "preempted")]
    assert not [e for e in trace.events if e["kind"] == "step_done"]


def test_the_end_of_an_episode_ends_the_running_steps(body):
    agent, trace = agent_for(body, (wait_for_fun(),))
    for _ in range(3):
        agent.tick()
    agent.close()
    (end,) = [e for e in trace.events if e["kind"] == "step_preempted"]
    assert end["reason"] == "episode_end" and end["step"] == "W" and end["ticks"] == 3


def test_a_completed_path_is_done_once_then_maintained(body):
    """The process stays active after its path completes; the re-runs are maintenance runs."""
    agent, trace = agent_for(body, (wait_for_fun(),), off_at=None)
    body.values["fun"] = 0.9
    agent.tick()  # fun triggers
    body.values["fun"] = 0.0
    for _ in range(4):
        agent.tick()
    (path_done,) = [e for e in trace.events if e["kind"] == "path_done"]
    assert path_done["process"] == "fun" and path_done["steps"] == ["W"]
    assert path_done["ticks"] == 1  # activated at tick 0, completed after one tick
    entries = [e for e in trace.events if e["kind"] == "step_entered"]
    assert [bool(e.get("maintain")) for e in entries][:3] == [False, True, True]
    done = [e for e in trace.events if e["kind"] == "step_done"]
    assert not done[0].get("maintain") and all(e["maintain"] for e in done[1:])


def test_a_failed_step_reports_its_ticks_and_the_process_replans(body):
    body.motor_results["m_a"] = [Result(0)]
    agent, trace = agent_for(body, (chase(),))
    for _ in range(20):  # M fails after 4 blocked movements; C after 4 failures of M
        agent.tick()
    failed = [e for e in trace.events if e["kind"] == "step_failed"]
    assert failed and all(e["ticks"] >= 1 for e in failed)
    assert any(e["kind"] == "adaptation" and e["action"] == "replan" for e in trace.events)


def test_an_anticipation_realised_by_a_child_is_checked_with_the_childs_outcome(body):
    """``p8 matches p7``-style anticipations are recorded like any other: condition as defined,
    the resolved expected value, the child's outcome, and whether it matched."""
    body.on_tick = lambda b, moved: b.values.update(s_dir=b.values["s_vec"])
    agent, trace = agent_for(body, (chase(),))
    agent.tick()
    agent.tick()
    checked = [e for e in trace.events if e["kind"] == "anticipation" and e["step"] == "C"
               and e["source"] == "s_dir"]
    assert checked[0]["condition"] == "s_dir is matches(s_vec)"
    assert checked[0]["expected"] == [1.0, 0.0]
    assert checked[0]["observed"] == "M done" and checked[0]["matched"] is True
