"""Compiled scenes kept per process (``bodies.arena.compiled``): a body built again for the same
room and start copies its physics, runs the episode a fresh build runs, and shares nothing that
a step or a fault changes."""

from __future__ import annotations

from pathlib import Path

import pytest

from embodied_pet import config, runner
from embodied_pet.bodies.arena import models
from embodied_pet.bodies.arena.compiled import CompiledScenes
from embodied_pet.bodies.arena.rooms import RoomSpec
from embodied_pet.bodies.dog import body as dog_body
from embodied_pet.bodies.mujoco import body as pet_body

SCENES = {"mujoco": pet_body.SCENES, "dog": dog_body.SCENES}


def _config(body: str, ticks: int, faults: list[list] | None = None) -> dict:
    cfg = config.for_body(config.defaults(), body)
    cfg.update(body=body, seed=3, ticks=ticks)
    if faults:
        cfg[body] = {**cfg[body], "faults": faults}
    return config.validate(cfg)


def _trajectory(cfg: dict) -> tuple[list[bytes], runner.Episode]:
    ep = runner.build(cfg, record_trace=False)
    states = []
    for _ in range(cfg["ticks"]):
        runner.step(ep)
        d = ep.body._d
        states.append(d.qpos.tobytes() + d.qvel.tobytes()
                      + repr([ep.body.need(n) for n in ("hunger", "play")]).encode())
    return states, ep


@pytest.mark.slow
@pytest.mark.parametrize("body", ["mujoco", "dog"])
def test_a_body_built_again_copies_the_compiled_scene_and_runs_the_same_episode(
        body: str, monkeypatch: pytest.MonkeyPatch) -> None:
    scenes = SCENES[body]
    scenes.clear()
    builds = []
    compile_ = scenes._build
    monkeypatch.setattr(scenes, "_build", lambda spec: builds.append(spec) or compile_(spec))
    cfg = _config(body, 6)
    first, a = _trajectory(cfg)
    again, b = _trajectory(cfg)
    assert len(builds) == 1  # the second body copied the scene
    assert again == first
    monkeypatch.setattr(scenes, "get", scenes._build)  # the physics as compiled, no copy
    fresh, _ = _trajectory(cfg)
    assert fresh == first
    assert b.body.physics.model.ptr is not a.body.physics.model.ptr
    assert b.body.physics.data.ptr is not a.body.physics.data.ptr
    assert b.body.mjcf_model is a.body.mjcf_model


@pytest.mark.slow
def test_a_fault_that_changes_its_bodys_model_leaves_the_next_body_as_built() -> None:
    scenes = SCENES["mujoco"]
    scenes.clear()
    fresh, _ = _trajectory(_config("mujoco", 8))
    scenes.clear()
    slipped, _ = _trajectory(_config("mujoco", 8, [["wheel_slip", 1]]))
    assert slipped != fresh  # the fault lowered this body's friction in its own model
    after, _ = _trajectory(_config("mujoco", 8))
    assert after == fresh


def test_an_edited_model_is_compiled_again(monkeypatch: pytest.MonkeyPatch,
                                           tmp_path: Path) -> None:
    folder = tmp_path / "models"
    folder.mkdir()
    for name in ("pet.xml", "room.xml", "scene.xml"):
        (folder / name).write_text((models.model_dir() / name).read_text())
    monkeypatch.setenv(models.MODELS_ENV, str(folder))
    pet_body.SCENES.clear()

    def fovy() -> float:
        physics = pet_body.MujocoBody(seed=0).physics
        return float(physics.model.cam_fovy[physics.model.name2id("chase", "camera")])

    assert fovy() == 60
    pet = folder / "pet.xml"  # an included file: the key's digest covers it
    pet.write_text(pet.read_text().replace('fovy="60"', 'fovy="70"'))
    assert fovy() == 70


class _Physics:
    def __init__(self, name: str) -> None:
        self.name, self.copies = name, 0

    def copy(self, share_model: bool = False) -> _Physics:
        self.copies += 1
        return _Physics(self.name)


def test_the_least_recently_built_scene_goes_first_and_a_negative_zero_is_its_own_room(
        tmp_path: Path) -> None:
    built: list[tuple[float, float, float]] = []

    def build(spec: RoomSpec) -> tuple[str, _Physics]:
        built.append(spec.pet_start)
        return "root", _Physics(repr(spec.pet_start))

    scenes = CompiledScenes(build, lambda: tmp_path, size=2)
    a, b, c = (RoomSpec(pet_start=(x, 0.0, 0.0)) for x in (0.1, 0.2, 0.3))
    for spec in (a, b, a, c, a, b):  # c pushes out b (a was used more recently), b is built again
        root, physics = scenes.get(spec)
        assert root == "root" and physics.name == repr(spec.pet_start)
    assert built == [a.pet_start, b.pet_start, c.pet_start, b.pet_start]
    scenes.get(RoomSpec(pet_start=(0.1, 0.0, -0.0)))  # equal to a's start, not the same room
    assert built[-1] == (0.1, 0.0, -0.0) and len(built) == 5
