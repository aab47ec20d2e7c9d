"""The configuration's recording options are the ones the recorders implement."""

from embodied_pet import config, gl
from embodied_pet.record import frames


def test_config_qualities_are_the_render_presets():
    assert config.QUALITIES == tuple(frames.QUALITIES)


def test_config_gl_backends_are_the_selectable_ones():
    assert config.GL_BACKENDS == gl.BACKENDS


def test_config_cameras_exist_in_the_pet_scene():
    from embodied_pet.bodies.mujoco.models import build_scene

    root = build_scene()
    for camera in config.CAMERAS:
        assert root.find("camera", camera) is not None, camera
