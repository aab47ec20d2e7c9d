"""The paper's grid world (section III, DESIGN section 5), rule by rule: Table I's primitives on the
grid, the need rates, movement round walls, the room's geometry and the layouts it accepts."""

import pytest

from embodied_pet.bodies.grid.body import GridBody, GridRates
from embodied_pet.bodies.grid.world import LAYOUTS, NEIGHBOURS, GridLayout, GridWorld, wall_layout
from embodied_pet.core.outcomes import Amplitude, Change, Result, Vector

FOOD = (10, 1)


def room(**kwargs):
    """A 20x15 room with one food cell at (10, 1) and the toy far away, unless told otherwise."""
    lay = {"food": (FOOD,), "toy_start": (18, 13), "agent_start": (10, 7), **kwargs}
    return GridLayout(**lay)


def move(body, *symbols):
    for s in symbols:
        body.primitives[s].initiate()
    body.tick()


def read(body, symbol):
    return body.primitives[symbol].read()


# -- the sensory primitives --------------------------------------------------------------------

def test_p1_is_the_food_smell_where_the_agent_stands():
    body = GridBody(room())
    assert read(body, "p1") == Amplitude(body.world.smell(body.world.food_distance, (10, 7)))
    move(body, "p6")
    assert body.cell == (10, 6)
    assert read(body, "p1") == Amplitude(body.world.smell(body.world.food_distance, (10, 6)))


def test_p2_is_1_when_a_move_brings_the_agent_nearer_the_food():
    body = GridBody(room())
    move(body, "p6")
    assert read(body, "p2") == Change(1)


def test_p2_is_minus_1_when_a_move_takes_the_agent_away_from_the_food():
    """S2's anticipation ``p2 is 1`` must be able to break: walking away lowers the smell."""
    body = GridBody(room())
    move(body, "p5")
    assert body.cell == (10, 8)
    assert read(body, "p2") == Change(-1)


def test_p2_is_0_while_the_smell_stays_the_same():
    body = GridBody(room())
    assert read(body, "p2") == Change(0)  # nothing has changed yet
    body.tick()
    assert read(body, "p2") == Change(0)
    move(body, "p3")  # along a line of equal path distance to the food
    assert read(body, "p2") == Change(0)


def test_p2_follows_each_move_not_the_first_reading():
    body = GridBody(room())
    move(body, "p6")
    move(body, "p5")
    assert read(body, "p2") == Change(-1)
    move(body, "p6")
    assert read(body, "p2") == Change(1)


def test_p7_points_to_the_neighbour_with_the_strongest_food_smell():
    body = GridBody(room(agent_start=(14, 5)))
    assert read(body, "p7") == Vector(-1, -1)
    body = GridBody(room(agent_start=(10, 9)))
    assert read(body, "p7") == Vector(0, -1)


def test_p7_can_point_into_the_edge_column():
    body = GridBody(room(food=((0, 7),), agent_start=(1, 8)))
    assert read(body, "p7") == Vector(-1, -1)
    assert body.world.smell(body.world.food_distance, (0, 8)) == 0.5
    assert body.world.food_distance[0, 12] == 5


def test_p7_is_reread_after_the_agent_moves():
    body = GridBody(room(agent_start=(12, 3)))
    assert read(body, "p7") == Vector(-1, -1)
    move(body, "p4", "p6")
    assert body.cell == (11, 2)
    assert read(body, "p7") == Vector(-1, -1)
    move(body, "p4")
    assert body.cell == (10, 2)
    assert read(body, "p7") == Vector(0, -1)


def test_p9_points_towards_the_toy_and_follows_it():
    body = GridBody(room(toy_start=(10, 11)))
    assert read(body, "p9") == Vector(0, 1)
    body = GridBody(room(toy_start=(6, 7)))
    assert read(body, "p9") == Vector(-1, 0)


def test_on_the_toys_cell_p9_is_the_agents_own_heading():
    body = GridBody(room(toy_start=(10, 7)))
    assert read(body, "p9") == read(body, "p8") == Vector(1, 0)


def test_p8_is_the_heading_of_the_last_movement():
    body = GridBody(room())
    assert read(body, "p8") == Vector(1, 0)  # before any movement
    move(body, "p4", "p5")
    assert read(body, "p8") == Vector(-1, 1)
    move(body, "p6")
    assert read(body, "p8") == Vector(0, -1)


def test_a_blocked_move_keeps_the_heading_and_the_cell():
    body = GridBody(room(walls=((11, 8),)))
    move(body, "p5")
    move(body, "p3")
    assert body.cell == (10, 8)
    assert read(body, "p8") == Vector(0, 1)


# -- the motor primitives ----------------------------------------------------------------------

@pytest.mark.parametrize("symbol,offset", [("p3", (1, 0)), ("p4", (-1, 0)), ("p5", (0, 1)),
                                           ("p6", (0, -1))])
def test_each_axis_primitive_moves_one_cell_along_its_axis_and_reports_success(symbol, offset):
    body = GridBody(room())
    move(body, symbol)
    assert body.cell == (10 + offset[0], 7 + offset[1])
    assert read(body, symbol) == Result(1)


@pytest.mark.parametrize("symbol,start", [("p3", (19, 7)), ("p4", (0, 7)), ("p5", (10, 14)),
                                          ("p6", (10, 0))])
def test_the_room_edge_blocks_a_move_with_result_0(symbol, start):
    body = GridBody(room(agent_start=start))
    move(body, symbol)
    assert body.cell == start
    assert read(body, symbol) == Result(0)


def test_the_edge_column_and_row_are_part_of_the_room():
    body = GridBody(room(agent_start=(1, 1)))
    move(body, "p4", "p6")
    assert body.cell == (0, 0)
    assert read(body, "p4") == read(body, "p6") == Result(1)


def test_walls_and_food_cells_block_a_move():
    body = GridBody(room(walls=((9, 7),), agent_start=(10, 7)))
    move(body, "p4")
    assert body.cell == (10, 7) and read(body, "p4") == Result(0)
    body = GridBody(room(agent_start=(10, 2)))
    move(body, "p6")
    assert body.cell == (10, 2) and read(body, "p6") == Result(0)


def test_a_diagonal_needs_both_side_cells_free_else_it_slides_along_a_free_axis():
    """A body cannot cut a corner between walls (design notes: 8-neighbour moves)."""
    body = GridBody(room(walls=((10, 8),)))
    move(body, "p3", "p5")
    assert body.cell == (11, 7)
    assert (read(body, "p3"), read(body, "p5")) == (Result(1), Result(0))
    assert read(body, "p8") == Vector(1, 0)


def test_a_diagonal_into_a_wall_slides_along_the_free_axis():
    body = GridBody(room(walls=((11, 8),)))
    move(body, "p3", "p5")
    assert body.cell == (11, 7)
    assert (read(body, "p3"), read(body, "p5")) == (Result(1), Result(0))


def test_a_diagonal_blocked_on_both_axes_does_not_move_and_reports_both():
    body = GridBody(room(walls=((11, 7), (10, 8))))
    move(body, "p3", "p5")
    assert body.cell == (10, 7)
    assert (read(body, "p3"), read(body, "p5")) == (Result(0), Result(0))
    assert body.need("hunger") == 0.0 and body.activity == "idle"


def test_initiating_an_axis_twice_in_a_tick_moves_one_cell():
    body = GridBody(room())
    move(body, "p3", "p3")
    assert body.cell == (11, 7)


def test_an_initiated_movement_is_executed_once():
    body = GridBody(room())
    move(body, "p3")
    body.tick()
    assert body.cell == (11, 7) and body.activity == "idle"


# -- needs ----------------------------------------------------------------------------------

def test_each_movement_step_costs_0_01_hunger_and_a_blocked_one_nothing():
    body = GridBody(room(walls=((11, 7),)))
    move(body, "p3")
    assert body.need("hunger") == 0.0 and body.activity == "idle"
    move(body, "p5")
    assert body.need("hunger") == pytest.approx(0.01) and body.activity == "moving"
    move(body, "p4", "p6")
    assert body.need("hunger") == pytest.approx(0.02)  # a diagonal is one movement step


def test_each_tick_next_to_food_lowers_hunger_by_0_1_diagonals_included():
    body = GridBody(room(agent_start=(11, 2)), GridRates(initial_hunger=0.5))
    assert body.next_to_food()
    body.tick()
    assert body.need("hunger") == pytest.approx(0.4) and body.activity == "eating"
    move(body, "p4")  # (10, 2): next to the food, a move and a meal in one tick
    assert body.need("hunger") == pytest.approx(0.31)


def test_two_cells_from_food_is_not_next_to_it():
    body = GridBody(room(agent_start=(12, 1)), GridRates(initial_hunger=0.5))
    assert not body.next_to_food()
    body.tick()
    assert body.need("hunger") == 0.5 and body.activity == "idle"


def test_play_grows_by_0_05_each_tick_away_from_the_toy():
    body = GridBody(room())
    for _ in range(3):
        body.tick()
    assert body.need("play") == pytest.approx(0.15)


def test_play_falls_by_0_1_each_tick_on_the_toy():
    body = GridBody(room(toy_start=(10, 8)), GridRates(initial_play=0.5))
    move(body, "p5")
    assert body.activity == "playing"
    assert body.need("play") == pytest.approx(0.4)


def test_playing_next_to_food_is_playing_and_eating():
    body = GridBody(room(toy_start=(11, 2), agent_start=(12, 2)),
                    GridRates(initial_hunger=0.5, initial_play=0.5))
    move(body, "p4")
    assert body.activity == "playing"
    assert body.need("hunger") == pytest.approx(0.41)
    assert body.need("play") == pytest.approx(0.4)


def test_needs_stay_within_0_and_1():
    body = GridBody(room(agent_start=(11, 2)), GridRates(initial_hunger=0.05, initial_play=0.98))
    body.tick()
    assert body.need("hunger") == 0.0 and body.need("play") == 1.0


def test_the_rates_are_the_papers_and_configurable():
    rates = GridRates()
    assert (rates.hunger_per_move, rates.hunger_per_eating_tick, rates.play_per_idle_tick,
            rates.play_per_playing_tick) == (0.01, -0.1, 0.05, -0.1)
    assert (rates.initial_hunger, rates.initial_play) == (0.0, 0.0)
    body = GridBody(room(), GridRates(hunger_per_move=0.2, play_per_idle_tick=0.3,
                                      initial_hunger=0.1, initial_play=0.2))
    assert body.need("hunger") == 0.1 and body.need("play") == 0.2
    move(body, "p3")
    assert body.need("hunger") == pytest.approx(0.3) and body.need("play") == pytest.approx(0.5)


@pytest.mark.parametrize("field", ["initial_hunger", "initial_play"])
@pytest.mark.parametrize("bad", [-0.1, 1.5])
def test_an_initial_need_outside_0_1_is_rejected_naming_it(field, bad):
    with pytest.raises(ValueError, match=rf"rates.{field} must be in \[0, 1\], got {bad}"):
        GridRates(**{field: bad})


def test_initial_needs_at_the_ends_of_0_1_are_accepted():
    assert GridBody(room(), GridRates(initial_hunger=1.0, initial_play=0.0)).need("hunger") == 1.0


# -- the toy --------------------------------------------------------------------------------

def test_the_toy_stays_put_while_the_agent_is_elsewhere():
    body = GridBody(room(toy_start=(5, 5)))
    for _ in range(5):
        body.tick()
    assert body.toy == (5, 5)


def test_the_toys_hops_are_seeded():
    def hops(seed):
        out = []
        for _ in range(10):
            body = GridBody(room(toy_start=(10, 8)), seed=seed)
            move(body, "p5")
            out.append(body.toy)
            seed += 100
        return out

    assert hops(1) == hops(1)
    assert len(set(hops(1))) > 1


def test_the_toy_hops_only_to_free_cells():
    body = GridBody(room(toy_start=(10, 8), walls=((9, 9), (10, 9), (11, 9), (9, 8), (11, 8),
                                                   (9, 7), (11, 7))))
    move(body, "p5")
    assert body.activity == "playing"
    assert body.toy == (10, 7)  # the agent's previous cell was the toy's only free neighbour


# -- the body's bookkeeping ---------------------------------------------------------------------

def test_a_new_body_has_the_papers_two_needs_and_is_idle():
    body = GridBody(room())
    assert {name: need.name for name, need in body.needs.items()} == {"hunger": "hunger",
                                                                      "play": "play"}
    assert body.activity == "idle" and body.tick_count == 0


def test_a_body_without_a_seed_is_seeded_with_0():
    def hop(**seed):
        body = GridBody(room(toy_start=(10, 8)), **seed)
        toys = []
        for _ in range(8):
            body.cell = body.toy
            body.tick()
            toys.append(body.toy)
        return toys

    assert hop() == hop(seed=0) != hop(seed=1)


def test_activity_is_moving_or_idle_away_from_food_and_toy():
    body = GridBody(room())
    body.tick()
    assert body.activity == "idle"
    move(body, "p3")
    assert body.activity == "moving"


def test_the_body_counts_ticks_of_one_time_unit():
    body = GridBody(room())
    assert body.time == 0.0
    for _ in range(3):
        body.tick()
    assert body.tick_count == 3 and body.time == 3.0 and body.time_step == 1.0


def test_pose_is_the_cell_and_the_heading():
    body = GridBody(room())
    move(body, "p4", "p6")
    assert body.pose() == (9.0, 6.0, -1.0, -1.0)
    move(body, "p3")
    assert body.pose() == (10.0, 6.0, 1.0, 0.0)
    move(body, "p6")
    assert body.pose() == (10.0, 5.0, 0.0, -1.0)
    assert all(type(v) is float for v in body.pose())


def test_the_grid_body_adds_no_episode_columns():
    body = GridBody(room())
    assert body.extra_columns == () and body.extras() == ()


def test_the_room_is_described_for_config_json():
    lay = GridLayout(walls=((4, 4),))
    assert GridBody(lay).describe() == {
        "width": 20, "height": 15, "food": [[3, 1], [10, 1], [16, 2]], "walls": [[4, 4]],
        "toy_start": [10, 11], "agent_start": [10, 7], "smell_decay": 0.9}


def test_the_figures_get_food_extent_cell_and_walls_centred_on_their_cells():
    geometry = GridBody(GridLayout(width=8, height=6, food=((3, 1),), walls=((4, 4),),
                                   toy_start=(5, 5), agent_start=(1, 1))).figure_geometry()
    assert geometry == {"food": [(3.0, 1.0)], "extent": (-0.5, 7.5, -0.5, 5.5), "cell": 1.0,
                        "walls": [(3.5, 3.5, 1.0, 1.0)]}
    assert all(type(v) is float for v in geometry["food"][0])


def test_the_body_binds_every_primitive_of_table_one():
    body = GridBody(room())
    assert sorted(body.primitives) == [f"p{i}" for i in range(1, 10)]
    assert all(body.primitives[s].spec.motor for s in ("p3", "p4", "p5", "p6"))


# -- the world: smell -----------------------------------------------------------------------

def test_smell_is_half_next_to_food_and_falls_by_the_decay_per_cell():
    world = GridWorld(room(smell_decay=0.8))
    d = world.food_distance
    assert world.smell(d, FOOD) == 0.5
    assert world.smell(d, (11, 2)) == 0.5
    assert world.smell(d, (10, 3)) == pytest.approx(0.5 * 0.8)
    assert world.smell(d, (10, 5)) == pytest.approx(0.5 * 0.8 ** 3)


def test_smell_is_zero_where_no_path_reaches():
    walls = tuple((x, 9) for x in range(20))
    world = GridWorld(room(walls=walls, toy_start=(1, 12), agent_start=(1, 12)))
    assert world.smell(world.food_distance, (5, 12)) == 0.0
    assert world.smell(world.food_distance, (5, 8)) > 0.0


def test_the_path_distance_goes_round_walls_and_through_corners():
    """Air passes the corner between two walls, which a body cannot (design notes)."""
    world = GridWorld(room(walls=((5, 5), (6, 6))))
    far = world.distances([(5, 6)])
    assert far[6, 5] == 1  # diagonally through the corner between the walls
    assert far[5, 5] == far[6, 6] > 1000  # walls are never reached
    assert far[5, 8] == 2 and far[9, 6] == 4


def test_p7_on_a_tie_prefers_an_axis_to_a_diagonal():
    world = GridWorld(room())
    d = world.distances([(10, 5)])
    assert world.strongest_neighbour(d, (10, 7)) == (0, -1)
    assert NEIGHBOURS[:4] == ((1, 0), (-1, 0), (0, 1), (0, -1))


def test_the_direction_is_stay_when_no_neighbour_smells():
    walls = tuple((x, 9) for x in range(20))
    world = GridWorld(room(walls=walls, toy_start=(1, 12), agent_start=(1, 12)))
    assert world.strongest_neighbour(world.food_distance, (5, 12)) == (0, 0)


def test_the_toys_smell_field_is_the_path_distance_from_its_cell():
    world = GridWorld(room())
    d = world.toy_distance((4, 4))
    assert d[4, 4] == 0 and d[7, 4] == 3 and d[7, 7] == 3
    assert world.toy_distance((4, 4)) is d
    assert world.toy_distance((5, 4))[4, 4] == 1


def test_a_body_steps_to_free_neighbours_without_cutting_corners_and_eats_from_all_8():
    world = GridWorld(room(walls=((1, 1),)))
    assert set(world.steps_from[(0, 0)]) == {(1, 0), (0, 1)}
    assert len(world.steps_from[(5, 5)]) == 8
    corner = GridWorld(room(walls=((1, 0),)))
    assert (1, 1) not in corner.steps_from[(0, 0)]  # the wall at (1, 0) blocks the diagonal
    assert world.food_adjacent == {(10 + dx, 1 + dy) for dx, dy in NEIGHBOURS}


def test_passable_cells_are_inside_the_room_and_neither_wall_nor_food():
    world = GridWorld(room(walls=((4, 4),)))
    assert world.passable((0, 0)) and world.passable((19, 14)) and world.passable((0, 14))
    assert not world.passable((4, 4)) and not world.passable(FOOD)
    for outside in ((-1, 3), (20, 3), (3, -1), (3, 15)):
        assert not world.passable(outside)


# -- the world: layouts ---------------------------------------------------------------------

def test_the_default_room_has_the_food_in_its_lower_part():
    lay = GridLayout()
    assert (lay.width, lay.height) == (20, 15)
    assert lay.food and all(y < lay.height / 3 for _, y in lay.food)
    assert lay.walls == () and lay.smell_decay == 0.9


def test_the_wall_layout_separates_play_area_and_food_with_a_gap_on_the_right():
    lay = wall_layout()
    assert set(lay.walls) == {(x, 6) for x in range(15)}
    assert lay.agent_start[1] > 6 and all(y < 6 for _, y in lay.food)
    assert GridWorld(lay).passable((15, 6))
    assert LAYOUTS["open"]() == GridLayout() and LAYOUTS["wall"]() == lay


def test_inside_covers_exactly_the_room():
    lay = GridLayout(width=5, height=4, food=((1, 1),), toy_start=(0, 0), agent_start=(2, 2))
    assert lay.inside((0, 0)) and lay.inside((4, 3)) and lay.inside((0, 3))
    for cell in ((-1, 0), (5, 0), (0, -1), (0, 4)):
        assert not lay.inside(cell)


@pytest.mark.parametrize("size", [(2, 10), (10, 2)])
def test_a_room_smaller_than_3x3_is_rejected(size):
    w, h = size
    with pytest.raises(ValueError, match=rf"grid size must be at least 3x3, got {w}x{h}"):
        GridLayout(width=w, height=h, food=((1, 1),), toy_start=(0, 0), agent_start=(0, 1))


def test_a_3x3_room_is_accepted():
    assert GridLayout(width=3, height=3, food=((1, 1),), toy_start=(0, 0), agent_start=(2, 2))


@pytest.mark.parametrize("decay", [0.0, 1.0, -0.5])
def test_smell_decay_must_be_strictly_between_0_and_1(decay):
    with pytest.raises(ValueError, match=rf"smell_decay must be in \(0, 1\), got {decay}"):
        room(smell_decay=decay)


def test_a_room_needs_food():
    with pytest.raises(ValueError, match="^grid layout needs at least one food cell$"):
        room(food=())


@pytest.mark.parametrize("name,cell", [("food", (20, 1)), ("walls", (0, 15)), ("toy_start", (-1, 0)),
                                       ("agent_start", (3, -1))])
def test_a_cell_outside_the_room_is_rejected_naming_it_and_the_bounds(name, cell):
    kwargs = {name: (cell,) if name in ("food", "walls") else cell}
    with pytest.raises(ValueError, match=rf"{name} cell \({cell[0]}, {cell[1]}\) is outside the room: "
                                         r"x must be in \[0, 19\] and y in \[0, 14\]"):
        room(**kwargs)


@pytest.mark.parametrize("name", ["toy_start", "agent_start"])
def test_a_start_on_a_wall_or_food_is_rejected(name):
    with pytest.raises(ValueError, match=rf"{name} \(4, 4\) is on a wall or food cell"):
        room(walls=((4, 4),), **{name: (4, 4)})
    with pytest.raises(ValueError, match=rf"{name} \(10, 1\) is on a wall or food cell"):
        room(**{name: FOOD})
