"""Anticipation mining: counts that a reader can check on a hand-written trace, the paper's
library confirmed on both bodies, a planted wrong anticipation weak, the report and the command."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from embodied_pet import config, runner
from embodied_pet.errors import ConfigError
from embodied_pet.learning import Memory, mine
from embodied_pet.learning import report as mine_report
from embodied_pet.learning.mining import CONFIRMED_AT
from embodied_pet.libraries import load_library
from embodied_pet.skills import pet

from helpers import cli, one_line

PLANTED = Path(__file__).parent / "libs" / "planted.py"


# -- a trace written by hand ----------------------------------------------------------------

def _folder(path: Path, events: list[dict[str, Any]], body: str = "grid") -> Path:
    path.mkdir(parents=True)
    (path / "config.json").write_text(json.dumps({
        "config": {"body": body, "library": "embodied_pet.skills.pet:LIBRARY"}, "seed": 0}))
    (path / "trace.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    return path


S1 = {"process": "hunger", "path": "hunger/S0/S1", "step": "S1"}
S2 = {"process": "hunger", "path": "hunger/S0/S1/S2", "step": "S2"}


def _s1_run(start: int, checks: list[bool], end: str, maintain: bool = False) -> list[dict]:
    """An S1 run: entered at ``start``, one ``p2 is 1`` check a tick (S2 done or failed), each
    after S2's check of ``p7 is ANYTHING``, ended by ``end`` the tick after the last."""
    out: list[dict] = [{"tick": start, "kind": "step_entered", **S1, "goal": "p1 is 0.5",
                        **({"maintain": True} if maintain else {})}]
    for i, held in enumerate(checks, 1):
        out.append({"tick": start + i, "kind": "anticipation", **S2, "source": "p7",
                    "condition": "p7 is ANYTHING", "expected": "ANYTHING",
                    "observed": [1, 0], "matched": True})
        out.append({"tick": start + i, "kind": "anticipation", **S1, "source": "p2",
                    "condition": "p2 is 1", "expected": 1,
                    "observed": f"S2 {'done' if held else 'failed'}", "matched": held})
    out.append({"tick": start + len(checks) + 1, "kind": f"step_{end}", **S1,
                "goal": "p1 is 0.5", "ticks": len(checks) + 1})
    return out


def test_a_hand_written_traces_counts_are_the_ones_a_reader_counts(tmp_path: Path) -> None:
    events = (_s1_run(0, [True, True, False], "done")      # reached: 2 of 3 held, lead 2
              + _s1_run(10, [True], "done")                  # reached: 1 of 1, lead 1
              + _s1_run(20, [False], "failed")               # failed: 0 of 1
              + _s1_run(30, [False, False], "preempted")     # the arbiter's: not counted
              + _s1_run(40, [False], "done", maintain=True))  # maintenance: not counted
    mined = mine(Memory.from_folders([_folder(tmp_path / "r", events)]), pet.LIBRARY)
    p2 = mined.find("grid", "S1", "p2 is 1")
    assert p2 is not None and p2.declared and p2.checked_by == "S1"
    assert (p2.reached, p2.failed, p2.support) == (2, 1, 2)
    assert (p2.held, p2.checks, p2.failed_held, p2.failed_checks) == (3, 4, 0, 1)
    assert p2.confidence == 0.75 and p2.lead == 1.5  # median of 2 and 1
    assert p2.verdict == "weak" and "rarely holds" in p2.why  # 0.75 < 0.9
    p7 = mined.find("grid", "S1", "p7 is ANYTHING")  # S2, a direct child, checks it
    assert p7 is not None and not p7.declared and p7.checked_by == "S2"
    assert (p7.held, p7.checks, p7.support, p7.verdict) == (4, 4, 2, "proposed")
    s0 = mined.of("grid", "S0")  # never ran: its anticipation listed, without evidence
    assert [(e.condition, e.verdict) for e in s0] == [("p1 is 0.5", "no evidence")]
    assert "| S0 | hunger is 0 | p1 is 0.5 | S0 | no evidence |" in mine_report.markdown(mined)


def test_a_condition_that_holds_as_often_when_the_goal_is_not_reached_is_weak(
        tmp_path: Path) -> None:
    reached = [_s1_run(100 * i, [True] * 9 + [False] if i == 0 else [True] * 10, "done")
               for i in range(3)]
    failed = [_s1_run(1000 + 10 * i, [True], "failed") for i in range(6)]
    events = [e for run in reached + failed for e in run]
    p2 = mine(Memory.from_folders([_folder(tmp_path / "r", events)]), pet.LIBRARY).find(
        "grid", "S1", "p2 is 1")
    assert p2 is not None and p2.confidence == pytest.approx(29 / 30)
    assert p2.confidence >= CONFIRMED_AT
    assert p2.when_failed == 1.0 and p2.verdict == "weak"
    assert "holds as often when the goal is not reached" in p2.why


def test_a_condition_that_never_broke_is_no_evidence_against_itself(tmp_path: Path) -> None:
    """``p7 is ANYTHING`` holds in failed runs as in reached ones: a precondition, not weak."""
    events = [e for i in range(3) for e in _s1_run(100 * i, [True] * 5, "done")]
    events += [e for i in range(6) for e in _s1_run(1000 + 10 * i, [True], "failed")]
    p7 = mine(Memory.from_folders([_folder(tmp_path / "r", events)]), pet.LIBRARY).find(
        "grid", "S1", "p7 is ANYTHING")
    assert p7 is not None and p7.when_failed == 1.0 and p7.verdict == "proposed"


# -- episodes of the paper's library and of a planted one ----------------------------------

def _runs(root: Path, library: str, episodes: list[tuple[str, int, int]]) -> Path:
    for body, seed, ticks in episodes:
        cfg = config.validate({**config.defaults(), "body": body, "seed": seed, "ticks": ticks,
                               "library": library,
                               "record": {"video": False, "rerun": False, "figures": False}})
        runner.run(cfg, root / f"{body}-{seed}")
    return root


@pytest.fixture(scope="module")
def paper_runs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _runs(tmp_path_factory.mktemp("paper"), config.DEFAULT_LIBRARY,
                 [("grid", s, 2000) for s in range(3)] + [("mujoco", s, 1000) for s in (0, 1)])


@pytest.mark.slow
@pytest.mark.parametrize("body", ["grid", "mujoco"])
def test_the_papers_links_are_confirmed_on_both_bodies(paper_runs: Path, body: str) -> None:
    mined = mine(Memory.from_folders([paper_runs]), pet.LIBRARY)
    for step, condition in (("S1", "p2 is 1"), ("S0", "p1 is 0.5")):
        row = mined.find(body, step, condition)
        assert row is not None and row.verdict == "confirmed", row
        assert row.confidence >= 0.9 and row.support > 0


@pytest.mark.slow
def test_a_planted_wrong_anticipation_is_weak_and_the_rest_stays_confirmed(
        tmp_path: Path) -> None:
    runs = _runs(tmp_path, str(PLANTED), [("grid", 0, 1000), ("grid", 1, 1000),
                                          ("mujoco", 0, 1000)])
    mined = mine(Memory.from_folders([runs]), load_library(str(PLANTED)))
    for body in ("grid", "mujoco"):
        planted = mined.find(body, "S4", "p2 is 1")
        assert planted is not None and planted.verdict == "weak", planted
        assert planted.confidence < 0.9
        assert mined.find(body, "S1", "p2 is 1").verdict == "confirmed"  # type: ignore[union-attr]


@pytest.mark.slow
def test_mine_writes_a_report_of_every_step_and_the_same_files_each_time(
        paper_runs: Path, tmp_path: Path) -> None:
    first, second = tmp_path / "a", tmp_path / "b"
    for out in (first, second):
        res = cli("mine", str(paper_runs), "--out", str(out))
        assert res.returncode == 0, res.stderr
    assert "grid (3 episodes):" in res.stdout and "mujoco (2 episodes):" in res.stdout
    for name in ("mine.md", "mine.html", "mine.csv"):
        assert (first / name).read_bytes() == (second / name).read_bytes(), name
    md = (first / "mine.md").read_text()
    for body in ("grid", "mujoco"):
        table = md.split(f"## {body}\n")[1].split("Evidence:")[0]
        for step in ("S0", "S1", "S2", "S3", "S4"):
            assert f"| {step} |" in table, (body, step)
    assert "| S1 | p1 is 0.5 | p2 is 1 | S1 | confirmed |" in md


def test_mine_refuses_what_is_no_run_folder_in_one_line(tmp_path: Path) -> None:
    res = cli("mine", str(tmp_path / "none"), "--out", str(tmp_path / "o"))
    assert res.returncode == 2 and "does not exist" in one_line(res)
    (tmp_path / "empty").mkdir()
    res = cli("mine", str(tmp_path / "empty"), "--out", str(tmp_path / "o"))
    assert res.returncode == 2 and "holds no run folder" in one_line(res)
    bad = _folder(tmp_path / "bad", _s1_run(0, [True], "done"))
    with (bad / "trace.jsonl").open("a") as f:
        f.write('{"tick": 9, "kind": "step_entered"}\n')  # no path
    res = cli("mine", str(bad), "--out", str(tmp_path / "o"))
    assert res.returncode == 2 and "line 5 of" in one_line(res) and "KeyError" in res.stderr
    assert not (tmp_path / "o").exists()


def test_runs_of_two_libraries_are_refused_whatever_the_library_named(tmp_path: Path) -> None:
    _folder(tmp_path / "runs" / "a", _s1_run(0, [True], "done"))
    other = _folder(tmp_path / "runs" / "b", _s1_run(0, [True], "done"))
    cfg = json.loads((other / "config.json").read_text())
    cfg["config"]["library"] = str(PLANTED) + ":LIBRARY"
    (other / "config.json").write_text(json.dumps(cfg))
    for extra in ([], ["--library", config.DEFAULT_LIBRARY]):
        res = cli("mine", str(tmp_path / "runs"), *extra, "--out", str(tmp_path / "o"))
        assert res.returncode == 2 and "mine the runs of one library at a time" in one_line(res)
    res = cli("mine", str(tmp_path / "runs" / "a"), "--library", str(PLANTED), "--out",
              str(tmp_path / "o"))  # one library's runs held against another's declarations
    assert res.returncode == 0, res.stderr


S0 = {"process": "hunger", "path": "hunger/S0", "step": "S0"}


def test_nested_runs_give_each_step_its_own_checks_and_the_next_link_as_a_proposal(
        tmp_path: Path) -> None:
    """S0 > S1 > S2: S0 declares p1 is 0.5 (S1 done), gets S1's p2 is 1 as a proposal, and not
    S2's p7 (a grandchild's check); a maintenance S0 run keeps its S1 run out too."""
    def s0(start: int, maintain: bool = False) -> list[dict]:
        inner = _s1_run(start + 1, [True, True], "done")
        return ([{"tick": start, "kind": "step_entered", **S0, "goal": "hunger is 0",
                  **({"maintain": True} if maintain else {})}] + inner
                + [{"tick": start + 4, "kind": "anticipation", **S0, "source": "p1",
                    "condition": "p1 is 0.5", "expected": 0.5, "observed": "S1 done",
                    "matched": True},
                   {"tick": start + 6, "kind": "step_done", **S0, "goal": "hunger is 0"}])
    events = s0(0) + s0(10) + s0(20, maintain=True)
    mined = mine(Memory.from_folders([_folder(tmp_path / "r", events)]), pet.LIBRARY)
    rows = {(e.condition, e.checked_by): e for e in mined.of("grid", "S0")}
    assert set(rows) == {("p1 is 0.5", "S0"), ("p2 is 1", "S1")}  # no p7 from S2
    assert (rows[("p1 is 0.5", "S0")].reached, rows[("p1 is 0.5", "S0")].lead) == (2, 2.0)
    proposal = rows[("p2 is 1", "S1")]
    assert (proposal.held, proposal.checks, proposal.verdict) == (4, 4, "proposed")
    s1 = mined.find("grid", "S1", "p2 is 1")
    assert s1 is not None and s1.reached == 2  # the S1 run inside the maintenance run is out


@pytest.mark.parametrize("failed_checks, verdict", [(4, "confirmed"), (5, "weak")])
def test_failed_runs_speak_against_a_condition_from_five_checks_on(
        tmp_path: Path, failed_checks: int, verdict: str) -> None:
    events = _s1_run(0, [True] * 19 + [False], "done")  # 0.95
    events += [e for i in range(failed_checks) for e in _s1_run(100 + 10 * i, [True], "failed")]
    p2 = mine(Memory.from_folders([_folder(tmp_path / "r", events)]), pet.LIBRARY).find(
        "grid", "S1", "p2 is 1")
    assert p2 is not None and p2.verdict == verdict


def test_a_summary_trace_or_a_broken_one_is_refused_naming_why(tmp_path: Path) -> None:
    summary = _folder(tmp_path / "summary", _s1_run(0, [True], "done"))
    cfg = json.loads((summary / "config.json").read_text())
    cfg["config"]["trace"] = "summary"
    (summary / "config.json").write_text(json.dumps(cfg))
    with pytest.raises(ConfigError, match="--trace summary.*run it again with --trace full"):
        Memory.from_folders([summary])
    twice = _s1_run(0, [True], "done")
    twice.insert(1, twice[0])
    with pytest.raises(ConfigError, match="line 2 of .* entered again while its run is open"):
        Memory.from_folders([_folder(tmp_path / "twice", twice)])
    with pytest.raises(ConfigError, match="line 1 of .* ends without having been entered"):
        Memory.from_folders([_folder(tmp_path / "end", _s1_run(0, [True], "done")[-1:])])
