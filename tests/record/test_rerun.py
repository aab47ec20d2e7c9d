"""RerunRecorder: recording.rrd of a MuJoCo and a grid run, verified and read back with the CLI."""

from __future__ import annotations

import csv
import itertools
import json
import math
import os
import re
import shutil
import subprocess
import sys
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from embodied_pet import config, runner
from embodied_pet.record.explain import event_text
from embodied_pet.record.rerun_log import RerunRecorder, recording_id
from embodied_pet.runner.folder import RunFolder

RERUN = shutil.which("rerun") or str(Path(sys.executable).parent / "rerun")
CLI_ENV = {**os.environ, "CI": "1"}  # the CLI skips its first-use analytics notice on CI
CHUNK = re.compile(r"with (\d+) rows .* - (/\S*) - data columns: \[(.*)\]")
TICKS = {"mujoco": 120, "grid": 200}


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([RERUN, *args], capture_output=True, text=True, env=CLI_ENV, timeout=120,
                          check=False)


def rerun_cli(*args: str) -> str:
    """stdout of ``rerun <args>``; fails the test on a non-zero exit."""
    done = run_cli(*args)
    assert done.returncode == 0, f"rerun {' '.join(args)} failed:\n{done.stderr[-2000:]}"
    return done.stdout


@dataclass
class Recorded:
    """A finished run with a recording, and what ``rerun rrd print`` lists of it."""

    episode: Any
    rrd: Path
    rows: Counter[tuple[str, str]]  # (entity, component) -> rows over all chunks
    events: list[dict[str, Any]]  # trace.jsonl
    steps: list[str]  # episode.csv's step column

    def of_kind(self, kind: str) -> list[dict[str, Any]]:
        return [e for e in self.events if e["kind"] == kind]

    def log_rows(self, entity: str) -> list[tuple[str, str]]:
        """(level, text) of every row of a TextLog entity, from ``rrd print -vvv``."""
        out = rerun_cli("rrd", "print", "-vvv", "--entity", entity, str(self.rrd))
        cells = [[c.strip() for c in line.strip("│ ").split("┆")]
                 for line in out.splitlines() if "│ row_" in line]
        return [(c[-2].strip("[]"), c[-1].strip("[]")) for c in cells]


def record(tmp: Path, body: str, **recorder: Any) -> Recorded:
    d = config.defaults()
    if body == "mujoco":
        d["mujoco"]["room"] = "blocked"  # an obstacle on the way to the dock, and odor that
        d["mujoco"]["odor_flow"] = "straight"  # leads straight at it: conflicts early
    else:
        d["grid"]["layout"] = "wall"
    cfg = config.validate({**d, "body": body, "ticks": TICKS[body]})
    ep = runner.run(cfg, tmp / body, recorders=[RerunRecorder(**recorder)])
    rrd = tmp / body / "recording.rrd"
    rows: Counter[tuple[str, str]] = Counter()
    for line in rerun_cli("rrd", "print", str(rrd)).splitlines():
        m = CHUNK.search(line)
        if m:
            for component in m.group(3).split():
                rows[(m.group(2), component)] += int(m.group(1))
    events = [json.loads(line) for line in (tmp / body / "trace.jsonl").read_text().splitlines()]
    with open(tmp / body / "episode.csv", newline="") as f:
        steps = [row["step"] for row in csv.DictReader(f)]
    return Recorded(ep, rrd, rows, events, steps)


@pytest.fixture(scope="module")
def mujoco_run(tmp_path_factory: pytest.TempPathFactory) -> Recorded:
    return record(tmp_path_factory.mktemp("rerun"), "mujoco")


@pytest.fixture(scope="module")
def grid_run(tmp_path_factory: pytest.TempPathFactory) -> Recorded:
    # small chunks: the recording is sent in several batches
    return record(tmp_path_factory.mktemp("rerun"), "grid", chunk_ticks=64)


@pytest.fixture(params=["mujoco", "grid"])
def run(request: pytest.FixtureRequest) -> Recorded:
    return request.getfixturevalue(f"{request.param}_run")


def test_recording_passes_rrd_verify(run: Recorded) -> None:
    done = run_cli("rrd", "verify", str(run.rrd))
    assert done.returncode == 0 and "verified without error" in done.stderr, done.stderr[-2000:]


def test_rrd_verify_catches_a_truncated_recording(grid_run: Recorded, tmp_path: Path) -> None:
    cut = tmp_path / "cut.rrd"
    cut.write_bytes(grid_run.rrd.read_bytes()[:-64])
    assert run_cli("rrd", "verify", str(cut)).returncode != 0


def test_needs_and_process_triggers_are_series_with_a_row_per_tick(run: Recorded) -> None:
    ticks = run.episode.config["ticks"]
    for entity in ("/needs/hunger", "/needs/play", "/processes/hunger", "/processes/play"):
        assert run.rows[(entity, "Scalars:scalars")] == ticks, entity


def test_every_threshold_is_a_series(run: Recorded) -> None:
    for name in ("hunger_on", "hunger_off", "hunger_yields", "play_on", "play_requires_hunger"):
        assert run.rows[(f"/needs/thresholds/{name}", "Scalars:scalars")] == 2, name


def test_pet_and_ball_have_a_transform_per_tick(run: Recorded) -> None:
    ticks = run.episode.config["ticks"]
    for entity in ("/world/pet", "/world/ball"):
        assert run.rows[(entity, "Transform3D:translation")] == ticks
        assert run.rows[(entity, "Transform3D:quaternion")] == ticks


def test_pet_shape_heading_and_ball_shape_are_static_below_their_transforms(run: Recorded) -> None:
    assert run.rows[("/world/pet/body", "Ellipsoids3D:half_sizes")] == 1
    assert run.rows[("/world/pet/heading", "Arrows3D:vectors")] == 1
    assert run.rows[("/world/ball/shape", "Ellipsoids3D:half_sizes")] == 1


def test_trail_is_a_line_strip_every_ten_ticks(run: Recorded) -> None:
    ticks = run.episode.config["ticks"]
    assert run.rows[("/world/trail", "LineStrips3D:strips")] == math.ceil(ticks / 10) + 1


def test_mujoco_room_has_floor_walls_docks_and_obstacles(mujoco_run: Recorded) -> None:
    rows = mujoco_run.rows
    assert rows[("/world/room/floor", "Boxes3D:half_sizes")] == 1
    assert rows[("/world/room/walls", "Boxes3D:half_sizes")] == 1
    assert rows[("/world/room/obstacles", "Boxes3D:half_sizes")] == 1
    assert rows[("/world/room/docks", "Cylinders3D:radii")] == 1


def test_grid_room_has_floor_walls_food_and_interior_walls(grid_run: Recorded) -> None:
    rows = grid_run.rows
    for name in ("floor", "walls", "obstacles", "food"):
        assert rows[(f"/world/room/{name}", "Boxes3D:half_sizes")] == 1, name


def test_mujoco_state_of_charge_is_a_series(mujoco_run: Recorded) -> None:
    assert mujoco_run.rows[("/body/soc", "Scalars:scalars")] == mujoco_run.episode.config["ticks"]


def test_recording_carries_a_default_blueprint(run: Recorded) -> None:
    assert run.rows[("/viewport", "ViewportBlueprint:root_container")] == 1


def test_step_log_has_a_row_for_each_change_of_the_step_path(run: Recorded) -> None:
    steps = run.steps
    changes = 1 + sum(a != b for a, b in itertools.pairwise(steps))
    logged = run.log_rows("/log/steps")
    assert len(logged) == changes
    assert logged[0][1] == (steps[0] or "(no active process)")


def test_every_conflict_is_a_warning_naming_step_source_expected_and_observed(
        run: Recorded) -> None:
    conflicts = run.of_kind("conflict")
    assert conflicts, "the scenario should produce conflicts"
    logged = [(lvl, t) for lvl, t in run.log_rows("/log/events") if t.startswith("conflict in")]
    assert len(logged) == len(conflicts)
    assert {lvl for lvl, _ in logged} == {"WARN"}
    first = event_text(conflicts[0])
    assert logged[0][1].rstrip("…") == first[:len(logged[0][1].rstrip("…"))]
    assert f"step {conflicts[0]['step']}" in first and " expected " in first and "observed" in first


def test_every_adaptation_is_an_info_event(run: Recorded) -> None:
    adaptations = run.of_kind("adaptation")
    logged = [lvl for lvl, t in run.log_rows("/log/events") if t.startswith("adaptation in")]
    assert adaptations and len(logged) == len(adaptations)
    assert set(logged) == {"INFO"}


def test_process_switches_are_events(run: Recorded) -> None:
    kinds = Counter(e["kind"] for e in run.events)
    logged = [t for _, t in run.log_rows("/log/events") if t.startswith("process ")]
    assert len(logged) == kinds["process_on"] + kinds["process_off"]


def test_recording_id_is_derived_from_seed_and_body(run: Recorded) -> None:
    cfg = run.episode.config
    rid = recording_id(cfg)
    assert rid.startswith(f"{cfg['body']}-seed{cfg['seed']}-")
    assert rid == recording_id(dict(cfg)) != recording_id({**cfg, "seed": cfg["seed"] + 1})
    assert f'StoreId(Recording, "embodied_pet", "{rid}")' in rerun_cli("rrd", "stats", str(run.rrd))


class Failing:
    """A recorder that breaks the run at a given tick."""

    def __init__(self, at: int) -> None:
        self.at = at

    def start(self, episode: Any, folder: Any) -> None: ...

    def on_tick(self, episode: Any) -> None:
        if len(episode.table.rows) == self.at:
            raise RuntimeError("boom")

    def finish(self, episode: Any) -> None: ...
    def abort(self) -> None: ...


def test_failing_run_leaves_no_recording(tmp_path: Path) -> None:
    cfg = config.validate({**config.defaults(), "body": "grid", "ticks": 50})
    rec = RerunRecorder()
    with pytest.raises(RuntimeError, match="boom"):
        runner.run(cfg, tmp_path / "run", recorders=[rec, Failing(at=20)])
    assert rec.path is not None and not rec.path.exists()
    assert not (tmp_path / "run" / "recording.rrd").exists()


def test_abort_removes_the_partial_file(tmp_path: Path) -> None:
    cfg = config.validate({**config.defaults(), "body": "grid", "ticks": 10})
    ep, rec = runner.build(cfg), RerunRecorder()
    with RunFolder(tmp_path / "run") as folder:
        rec.start(ep, folder)
        for _ in range(5):
            runner.step(ep)
            rec.on_tick(ep)
        assert rec.path is not None and rec.path.exists()
        rec.abort()
        assert not rec.path.exists()


def test_images_without_a_frame_source_are_refused() -> None:
    with pytest.raises(ValueError, match="frame_source"):
        RerunRecorder(images=True)


def test_images_are_logged_as_jpeg_every_k_ticks(tmp_path: Path) -> None:
    frame = np.full((48, 64, 3), 128, np.uint8)
    cfg = config.validate({**config.defaults(), "body": "grid", "ticks": 23})
    runner.run(cfg, tmp_path / "run", recorders=[
        RerunRecorder(images=True, frame_source=lambda: frame, image_every=5)])
    out = rerun_cli("rrd", "print", str(tmp_path / "run" / "recording.rrd"))
    images = [m for m in map(CHUNK.search, out.splitlines()) if m and m.group(2) == "/camera/image"]
    assert sum(int(m.group(1)) for m in images) == 5  # ticks 0, 5, 10, 15, 20
    assert "EncodedImage:blob" in images[0].group(3)
