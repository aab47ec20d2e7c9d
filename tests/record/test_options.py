"""The configuration's recording options are the ones the recorders and the views implement."""

from embodied_pet import config, gl
from embodied_pet.bodies import contract, registry, rendering


def test_config_qualities_are_every_views_render_presets():
    assert config.QUALITIES == contract.QUALITIES == tuple(rendering.QUALITIES)


def test_config_gl_backends_are_the_selectable_ones():
    assert config.GL_BACKENDS == gl.BACKENDS


def test_the_mujoco_kinds_cameras_exist_in_the_pet_scene():
    from embodied_pet.bodies.arena.models import build_scene

    root = build_scene()
    cameras = registry.builtin("mujoco").cameras
    assert cameras and cameras[0] == "track"
    for camera in cameras:
        assert root.find("camera", camera) is not None, camera
