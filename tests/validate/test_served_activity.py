"""A library whose derived need's activity the body does not know (issue 17, item 3): resting at a
dock, which both bodies report as ``eating``, is ``resting`` in episode.csv, episodes.csv and
Fig. 5, and the library validates with a criteria file that narrows one metric."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest

from embodied_pet import config, metrics, runner
from embodied_pet.runner import figures
from embodied_pet.runner.episode import resolved_config
from embodied_pet.validate import validate
from embodied_pet.validate.criteria import broken, load_criteria

REST = str(Path(__file__).parent / "libs" / "rest.py") + ":LIBRARY"
TICKS = 1500


def rest_config(body: str = "grid", ticks: int = TICKS) -> dict:
    lib = config.load_library(REST)
    return config.validate({**config.defaults(lib), "body": body, "library": REST,
                            "ticks": ticks})


@pytest.fixture(scope="module")
def grid():
    """The rest library's grid episode, tick by tick: the episode and, per tick, what the body
    reported, which process was active and whether the pet was next to food."""
    ep = runner.build(rest_config())
    ticks = []
    for _ in range(TICKS):
        runner.step(ep)
        ticks.append((ep.body.activity, ep.agent.arbiter.active_process, ep.body.next_to_food()))
    ep.agent.close()
    return ep, ticks


def test_resting_at_food_while_rest_is_active_is_resting_in_the_activity_column(grid):
    ep, ticks = grid
    column = ep.table.column("activity")
    resting = [i for i, a in enumerate(column) if a == "resting"]
    assert len(resting) > 100
    for i, (body_activity, active, at_food) in enumerate(ticks):
        if active == "rest" and body_activity == "eating":
            assert at_food and column[i] == "resting"
        elif body_activity == "eating":  # hunger eats, or a process passes the food
            assert column[i] == "eating"
        else:
            assert column[i] == body_activity
    assert all(ticks[i][1] == "rest" and ticks[i][2] for i in resting)
    assert "eating" in column  # hunger still eats: its ticks are not resting


def test_rest_efficiency_counts_the_resting_ticks(grid):
    ep, _ = grid
    rows = metrics.read_rows(ep.table.to_csv())
    row = metrics.episode_metrics(rows, ep.trace.events, resolved_config(ep)["room"],
                                  metrics.processes_of(ep.library))
    active = sum(r["rest_active"] == "1" for r in rows)
    resting = sum(r["activity"] == "resting" for r in rows)
    assert row["rest.efficiency"] == round(resting / active, 6) > 0.5
    assert row["resting.places"] >= 1
    assert row["hunger.efficiency"] > 0 and row["play.efficiency"] > 0


def test_fig5_counts_and_names_resting(grid, tmp_path):
    ep, _ = grid
    path = tmp_path / "episode.csv"
    path.write_text(ep.table.to_csv())
    processes = [(p.name, p.need, p.activity) for p in ep.library.processes]
    _, counts = figures.read_episode(path, processes, ep.body.figure_geometry()["cell"])
    assert sum(counts["resting"].values()) == ep.table.column("activity").count("resting")
    assert sum(counts["eating"].values()) == ep.table.column("activity").count("eating")
    assert figures.fig5_title(processes, "grid") == \
        "Occurrences of eating, playing and resting (grid pet)"


def test_a_run_folder_draws_resting_in_fig5_and_each_process_by_its_name_in_fig4(
        tmp_path, monkeypatch):
    drawn: dict[str, dict] = {}

    def capture(name, real):
        def draw(*args, **kwargs):
            drawn[name] = {"args": args, **kwargs}
            return real(*args, **kwargs)
        return draw

    monkeypatch.setattr(figures, "fig4_needs", capture("fig4", figures.fig4_needs))
    monkeypatch.setattr(figures, "fig5_occurrences", capture("fig5", figures.fig5_occurrences))
    ep = runner.run(rest_config(ticks=600), tmp_path / "run")
    assert ep.folder is not None
    rows = metrics.read_rows((ep.folder / "episode.csv").read_text())
    resting = sum(r["activity"] == "resting" for r in rows)
    assert resting > 0
    fig5 = drawn["fig5"]
    assert fig5["title"] == "Occurrences of eating, playing and resting (grid pet)"
    assert sum(fig5["args"][0]["resting"].values()) == resting
    assert [name for name, _, _ in drawn["fig4"]["processes"]] == ["hunger", "play", "rest"]
    assert [figures.trigger_label(p) for p in ("hunger", "rest")] == \
        ["hunger\ntrigger", "rest\ntrigger"]
    assert (ep.folder / "fig5_occurrences.png").stat().st_size > 0


def test_the_library_validates_with_a_criteria_file_that_narrows_rest_efficiency(tmp_path):
    path = tmp_path / "rest.toml"
    path.write_text('[all]\n"rest.efficiency" = ">= 0.5"   # over the default "*.efficiency > 0"\n')
    report = validate(library=REST, bodies=("grid",), seeds=range(1), ticks=TICKS, workers=1,
                      criteria=path)
    assert report.passed, report.failures
    (row,) = report.episodes
    assert row["status"] == "ok" and row["rest.efficiency"] >= 0.5
    assert row["resting.places"] >= 1
    # the named metric replaced the wildcard for rest alone: a stricter bound breaks rest only
    stricter = tmp_path / "strict.toml"
    stricter.write_text('[all]\n"rest.efficiency" = ">= 0.99"\n')
    chosen = load_criteria(stricter, ["grid"], {"grid": (row["room"],)})
    assert [m for _, m, _ in broken(chosen, "grid", row["room"], row)] == ["rest.efficiency"]
    assert any(c.metric == "*.efficiency" for c in chosen)


@pytest.mark.slow
def test_on_the_mujoco_pet_resting_at_a_dock_is_resting_too():
    ep = runner.build(rest_config("mujoco", 600))
    reported: Counter[tuple[str, str | None]] = Counter()
    for _ in range(600):
        runner.step(ep)
        reported[(ep.body.activity, ep.agent.arbiter.active_process)] += 1
    ep.agent.close()
    column = Counter(ep.table.column("activity"))
    assert column["resting"] == reported[("eating", "rest")] > 0
    assert column["eating"] == sum(n for (a, p), n in reported.items()
                                   if a == "eating" and p != "rest")
