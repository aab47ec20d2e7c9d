"""The structural policy and the observation/action encoding it relies on."""

from __future__ import annotations

import numpy as np
import pytest

from embodied_pet.core.outcomes import Amplitude, Change, Result, Vector
from embodied_pet.core.primitives import PrimitiveSpec
from embodied_pet.envs import ACTION_NAMES, MOVEMENTS, StructuralPolicy, interface
from embodied_pet.envs.policy import ObservedBody
from embodied_pet.skills.pet import PRIMITIVES


def test_the_nine_actions_are_none_the_four_axes_and_the_four_diagonals() -> None:
    assert dict(zip(ACTION_NAMES, interface.PRIMITIVES_OF, strict=True)) == {
        "none": (), "+x": ("p3",), "-x": ("p4",), "+y": ("p5",), "-y": ("p6",),
        "+x+y": ("p3", "p5"), "-x+y": ("p4", "p5"), "-x-y": ("p4", "p6"), "+x-y": ("p3", "p6")}
    assert sorted(MOVEMENTS) == [(x, y) for x in (-1, 0, 1) for y in (-1, 0, 1)]


@pytest.mark.parametrize("outcome", [Amplitude(0.5), Amplitude(0.1234567891234), Change(-1),
                                     Result(0), Vector(0.6, -0.8), Vector(0.0, 1.0)])
def test_an_outcome_survives_the_observation_exactly(outcome) -> None:
    assert interface.decode(outcome.kind, interface.encode(outcome)) == outcome


def test_the_discrete_outcomes_count_from_0_and_the_scalars_are_1_d() -> None:
    assert [int(interface.encode(Change(v))) for v in (-1, 0, 1)] == [0, 1, 2]
    assert interface.encode(Amplitude(0.25)).shape == (1,)
    assert interface.encode_level(0.3).shape == (1,)
    assert interface.decode_level(interface.encode_level(0.1234567891234)) == 0.1234567891234


def test_a_vector_is_observed_at_unit_length() -> None:
    x, y = interface.encode(Vector(1, -1))
    assert (x, y) == pytest.approx((2 ** -0.5, -(2 ** -0.5)))


def test_the_policy_returns_the_movement_the_steps_initiate() -> None:
    """Hungry and next to nothing: S0..S3 follow the food direction p7, here (1, 1)."""
    obs = {s: interface.encode(v) for s, v in {
        "p1": Amplitude(0.2), "p2": Change(1), "p3": Result(1), "p4": Result(1),
        "p5": Result(1), "p6": Result(1), "p7": Vector(1, 1), "p8": Vector(1, 0),
        "p9": Vector(0, 1)}.items()}
    obs.update(hunger=interface.encode_level(0.8), play=interface.encode_level(0.1))
    policy = StructuralPolicy()
    assert ACTION_NAMES[policy(obs)] == "+x+y"
    assert policy.active_process == "hunger" and policy.path.endswith(":p3+p5")


def test_an_observation_without_a_primitive_names_what_it_has() -> None:
    with pytest.raises(KeyError, match="no 'p2'.*'p1'"):
        StructuralPolicy()({"p1": np.array([0.1])})


def test_opposite_movements_in_one_tick_are_no_action() -> None:
    body = ObservedBody(PRIMITIVES)
    body.primitives["p3"].initiate()
    with pytest.raises(ValueError, match="p4 and \\['p3'\\].*opposite"):
        body.primitives["p4"].initiate()


def test_a_motor_primitive_that_is_no_movement_is_refused() -> None:
    specs = {**PRIMITIVES, "p10": PrimitiveSpec("p10", "Result", "wag the tail", motor=True)}
    with pytest.raises(ValueError, match="\\['p10'\\].*not movements"):
        ObservedBody(specs)
