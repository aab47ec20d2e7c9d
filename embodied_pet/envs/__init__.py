"""The pet as a dm_env and a Gymnasium environment, and the structural agent as a policy.

Importing this package registers the Gymnasium id ``embodied_pet/Pet-v0``::

    import gymnasium, embodied_pet.envs
    env = gymnasium.make("embodied_pet/Pet-v0")  # the MuJoCo pet; body= names another

The dm_env side is :func:`embodied_pet.suite.load`. Both step one :class:`PetTask`; the
structural agent drives either through :class:`StructuralPolicy`.
"""

from gymnasium.envs.registration import register, registry

from embodied_pet.envs.episode import EpisodeLog, Played, play
from embodied_pet.envs.gym import ENV_ID
from embodied_pet.envs.interface import ACTION_NAMES, MOVEMENTS, ActionError
from embodied_pet.envs.policy import StructuralPolicy
from embodied_pet.envs.task import TASKS, EpisodeEnded, PetTask

if ENV_ID not in registry:
    register(id=ENV_ID, entry_point="embodied_pet.envs.gym:PetEnv",
             vector_entry_point="embodied_pet.envs.gym:make_vector")

__all__ = ["ACTION_NAMES", "ENV_ID", "MOVEMENTS", "TASKS", "ActionError", "EpisodeEnded",
           "EpisodeLog", "PetTask", "Played", "StructuralPolicy", "play"]
