<mujoco model="pet scene">
  <!--
    The pet in the default room, with lights, an overview camera and the off-screen buffer for
    1080p video. The pet starts at rest at the room centre, facing +x; code re-places it.
  -->
  <include file="pet.xml"/>
  <include file="room.xml"/>

  <!-- 0.01 s steps: stable and warning-free (tests/bodies/mujoco/test_stability.py); bodies at
    rest sleep (a docked pet, a resting ball); autoreset off: a diverged state raises -->
  <option timestep="0.01">
    <flag autoreset="disable" sleep="enable"/>
  </option>

  <visual>
    <global offwidth="1920" offheight="1080" azimuth="90" elevation="-50"/>
    <quality shadowsize="2048"/>
    <headlight active="true" ambient="0.3 0.3 0.3" diffuse="0.4 0.4 0.4" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0"
      width="32" height="192"/>
  </asset>

  <worldbody>
    <!-- a spot light, not a directional one: a directional light's shadow map spans the whole
      floor and speckles it (shadow acne) at shadowsize 2048 -->
    <light name="sun" pos="0 0 5" dir="0 0 -1" cutoff="60" exponent="1" diffuse="0.7 0.7 0.7"
      castshadow="true"/>
    <light name="fill" pos="0 -3 3" dir="0 1 -1" diffuse="0.2 0.2 0.2" castshadow="false"/>
    <camera name="overview" pos="0 -4.6 5.5" xyaxes="1 0 0 0 0.766 0.643" fovy="45"/>
  </worldbody>
</mujoco>
