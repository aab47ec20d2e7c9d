"""The registry of bodies: built-in names, plug-ins by module or file, and what they give."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from embodied_pet import config, runner
from embodied_pet.bodies import registry
from embodied_pet.bodies.kind import DEFAULT_ROOM, BodyKind
from embodied_pet.errors import ConfigError

from helpers import cli

PLUGIN = Path(__file__).parent / "plugins" / "renamed_grid.py"


def test_every_built_in_body_registers_a_kind_of_its_name_with_its_default_room():
    kinds = registry.kinds()
    assert [k.name for k in kinds] == list(registry.BUILTIN) == list(registry.names())
    for kind in kinds:
        assert kind.default_room in kind.rooms and kind.view is not None and kind.summary
        assert kind.resolve_room(DEFAULT_ROOM) == kind.default_room
        assert set(kind.rooms) <= set(kind.room_choices())
        assert kind.resolve_room("no such room") is None
    assert registry.DEFAULT_BODY in registry.BUILTIN
    assert set(registry.DEFAULT_BODIES) <= set(registry.BUILTIN)


def test_each_built_in_kind_gives_the_defaults_the_configuration_holds():
    cfg = config.defaults()
    for kind in registry.kinds():
        assert cfg[kind.name] == kind.defaults() == kind.parse(cfg[kind.name]).to_dict()


def test_an_unknown_body_is_refused_listing_the_built_in_ones_and_the_plug_in_syntax():
    with pytest.raises(ConfigError) as err:
        registry.get("hovercraft")
    assert "'hovercraft'" in str(err.value) and "module:attr" in str(err.value)
    assert all(name in str(err.value) for name in registry.names())


def test_a_plug_in_body_loads_from_its_file_with_the_attribute_defaulting_to_body():
    kind = registry.get(str(PLUGIN))
    assert isinstance(kind, BodyKind) and kind.name == "renamed"
    assert registry.get(f"{PLUGIN}:BODY") is kind


@pytest.mark.parametrize("attr, says", [
    ("MISSING", "has no attribute 'MISSING'; its BodyKind objects: ['BODY', 'SHADOW']"),
    ("NOT_A_BODY", "is of type int, not a BodyKind"),
    ("SHADOW", "is named 'grid', the name of a built-in body"),
])
def test_a_plug_in_that_is_not_a_body_of_its_own_is_refused_naming_why(attr, says):
    with pytest.raises(ConfigError, match="body ") as err:
        registry.get(f"{PLUGIN}:{attr}")
    assert says in str(err.value)


def test_a_plug_in_file_that_does_not_exist_is_refused_naming_the_path(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        registry.get(str(tmp_path / "robot.py"))


def test_a_plug_in_file_is_stored_with_its_absolute_path(monkeypatch):
    monkeypatch.chdir(PLUGIN.parent)
    assert registry.canonical("renamed_grid.py") == f"{PLUGIN}:BODY"
    assert registry.canonical("grid") == "grid"
    assert registry.canonical("my_pkg.robot:BODY") == "my_pkg.robot:BODY"


def test_a_configuration_of_a_plug_in_body_has_its_section_and_validates():
    cfg = config.validate(config.resolve({"ticks": 20}, body=f"{PLUGIN}:BODY"))
    assert cfg["body"] == f"{PLUGIN}:BODY" and cfg["renamed"] == registry.get(str(PLUGIN)).defaults()
    bad = config.resolve({"renamed": {"layout": "maze"}}, body=str(PLUGIN))
    with pytest.raises(ConfigError, match="grid.layout must be one of"):
        config.validate(bad)


def test_a_plug_in_runs_the_same_episode_as_the_body_it_wraps():
    """The renamed grid is the grid: a plug-in's episode is the one its maker makes."""
    plug = runner.simulate(config.validate(config.resolve({"ticks": 150}, body=str(PLUGIN))))
    grid = runner.simulate(config.validate(config.resolve({"ticks": 150}, body="grid")))
    assert plug.body_name == "renamed" and grid.body_name == "grid"
    assert plug.table.to_csv() == grid.table.to_csv()


@pytest.mark.slow
def test_a_run_of_a_plug_in_from_another_folder_writes_its_folder_named_after_it(tmp_path):
    res = cli("run", "--body", str(PLUGIN), "--ticks", "30", "--no-video", "--no-rerun",
              "--no-figures", "--quiet", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    (folder,) = (tmp_path / "runs").iterdir()
    assert folder.name.startswith("renamed-seed0-")
    saved = json.loads((folder / "config.json").read_text())
    assert saved["config"]["body"] == f"{PLUGIN}:BODY"
    again = cli("run", "--config", str(folder / "config.json"), "--out", str(tmp_path / "again"),
                "--no-video", "--no-rerun", "--no-figures", "--quiet", cwd=PLUGIN.parent)
    assert again.returncode == 0, again.stderr
    assert (tmp_path / "again" / "episode.csv").read_text() == (folder / "episode.csv").read_text()


def test_two_bodies_of_one_name_are_refused(tmp_path):
    copy = tmp_path / "copy.py"
    copy.write_text(PLUGIN.read_text())
    assert len(registry.get_all([str(PLUGIN), f"{PLUGIN}:BODY"])) == 1  # one body, named twice
    with pytest.raises(ConfigError, match="two bodies are named 'renamed'"):
        registry.get_all([str(PLUGIN), str(copy)])


def test_a_plug_in_runs_in_validate_s_workers_and_gets_its_parity_column(tmp_path):
    from embodied_pet.validate import validate

    report = validate(bodies=("grid", str(PLUGIN)), seeds=range(2), ticks=120, workers=2,
                      out=tmp_path / "v")
    assert [j.body for j in report.jobs] == ["grid", "grid", "renamed", "renamed"]
    assert all("error" not in r for r in report.results)
    assert report.episodes[0] == {**report.episodes[2], "body": "grid"}  # the same episodes
    parity = (tmp_path / "v" / "report.md").read_text()
    assert "renamed success" in parity and "grid success" in parity


def test_a_plug_in_is_a_gymnasium_env_that_passes_its_checker():
    import gymnasium
    from gymnasium.utils.env_checker import check_env

    import embodied_pet.envs  # noqa: F401 - registers the env

    env = gymnasium.make("embodied_pet/Pet-v0", body=str(PLUGIN), ticks=20,
                         render_mode="rgb_array")
    check_env(env.unwrapped, skip_render_check=False)
    env.reset(seed=3)
    assert env.render().shape == (240, 320, 3)
    env.close()


def test_a_plug_in_body_may_not_be_named_after_a_run_field_nor_lack_its_room_field(tmp_path):
    for name, extra, says in (("record", "", "names no run field"),
                              ("fine", ", room_field='room'", "room_field 'room' is not a field")):
        path = tmp_path / f"{name}.py"
        path.write_text("from embodied_pet.bodies.grid import kind as grid\n"
                        "from embodied_pet.bodies.kind import BodyKind\n"
                        f"BODY = BodyKind(name={name!r}, make=grid.KIND.make, "
                        "settings=grid.KIND.settings, rooms=grid.KIND.rooms, "
                        f"default_room='open'{extra})\n")
        res = cli("run", "--body", str(path), "--ticks", "5", "--no-video", "--no-rerun",
                  "--no-figures")
        assert res.returncode == 2 and says in res.stderr, res.stderr
        assert len(res.stderr.strip().splitlines()) == 1


def test_a_plug_ins_run_configuration_runs_another_body(tmp_path):
    run = tmp_path / "plug"
    res = cli("run", "--body", str(PLUGIN), "--ticks", "20", "--no-video", "--no-rerun",
              "--no-figures", "--quiet", "--out", str(run))
    assert res.returncode == 0, res.stderr
    other = cli("run", "--config", str(run / "config.json"), "--body", "grid", "--out",
                str(tmp_path / "grid"), "--no-video", "--no-rerun", "--no-figures", "--quiet")
    assert other.returncode == 0, other.stderr
    assert (tmp_path / "grid" / "episode.csv").read_bytes() == (run / "episode.csv").read_bytes()


def test_validate_names_a_plug_in_twice_and_runs_it_once(tmp_path):
    from embodied_pet.validate import validate

    report = validate(bodies=(str(PLUGIN), f"{PLUGIN}:BODY"), seeds=range(1), ticks=20,
                      workers=1)
    assert [j.body for j in report.jobs] == ["renamed"]
