"""Every malformed shape of a criteria file is one ConfigError line naming the file, the key
path and what it must be (never a traceback from reading it)."""

from __future__ import annotations

import pytest

from embodied_pet.errors import ConfigError
from embodied_pet.validate.criteria import load_criteria

from helpers import cli, one_line

BODIES = ["grid", "mujoco"]
ROOMS = {"grid": ("open", "wall"), "mujoco": ("default", "small")}


RULES = '([{}] then lines such as "play.efficiency" = ">= 0.5")'


@pytest.mark.parametrize("text,says", [
    ("[grid]\nrooms = {open = 5}\n",
     f"grid.rooms.open must be a table of rules {RULES.format('grid.rooms.open')}, got 5"),
    ("[grid]\nrooms = 5\n",
     "grid.rooms must be a table of rooms, each a table of rules ([grid.rooms.<room>]), got 5"),
    ("[mujoco.rooms]\nsmall = \"x\"\n", "mujoco.rooms.small must be a table of rules"),
    ("grid = 5\n", f"grid must be a table of rules {RULES.format('grid')}, got 5"),
    ("all = [1, 2]\n", f"all must be a table of rules {RULES.format('all')}, got [1, 2]"),
    ('"play.efficiency" = ">= 0.5"\n',
     "\"play.efficiency\" = '>= 0.5' is in no table; put rules under [all] or a body's table"),
    ('[all]\n"play.efficiency" = 0.5\n',
     'all."play.efficiency" = 0.5 must be a comparison and a number, e.g. ">= 0.5"'),
    ('[grid.rooms.open]\n"play.efficiency" = [1]\n',
     'grid.rooms.open."play.efficiency" = [1] must be a comparison'),
    ("[grid.rooms.open.deeper]\na = 1\n", "grid.rooms.open.deeper = {'a': 1} must be a comparison"),
    ('[all.rooms.open]\n"hunger.max" = "<= 1"\n', "all.rooms: [all] has no rooms"),
    ("replace = 1\n", "replace must be true or false, got 1"),
    ("[grid.rooms.attic]\n", "[grid.rooms.attic] names no room of grid"),
])
def test_a_malformed_criteria_file_is_one_line_naming_the_key(tmp_path, text, says):
    path = tmp_path / "c.toml"
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_criteria(path, BODIES, ROOMS)
    message = str(err.value)
    assert message.startswith(f"criteria file {str(path)!r}: ") and says in message, message
    assert "\n" not in message


def test_validate_exits_2_on_a_room_that_is_no_table(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text("[grid]\nrooms = {open = 5}\n")
    out = tmp_path / "v"
    res = cli("validate", "--bodies", "grid", "--ticks", "50", "--seeds", "0", "--workers", "1",
              "--criteria", str(path), "--out", str(out))
    assert res.returncode == 2, res.stderr
    assert "grid.rooms.open must be a table of rules" in one_line(res) and not out.exists()


def test_well_formed_scopes_still_load(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('replace = true\n[all]\n"hunger.max" = "<= 0.9"\n[grid]\n"play.max" = "< 1"\n'
                    '[grid.rooms.wall]\n"*.efficiency" = ">= 0"\n')
    assert [(c.scope, c.text) for c in load_criteria(path, BODIES, ROOMS)] == [
        ("all", "hunger.max <= 0.9"), ("grid", "play.max < 1"), ("grid.wall", "*.efficiency >= 0")]
