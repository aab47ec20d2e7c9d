<mujoco model="pet">
  <!--
    A small differential-drive pet: a round chassis (radius 0.1 m) on two driven wheels
    (radius 0.04 m, track 0.22 m) and a low-friction rear caster, with a front bumper, a nose of
    three sites and an IMU. The body frame sits at the axle centre (0.04 m above the floor when
    resting), x forward, y left, z up. Mass 1.5 kg; the centre of mass lies between the axle and
    the caster so the pet rests on three contacts and never tips forward.
    Drive: fixed tendons `forward` (m) and `turn` (rad) turn wheel angles into forward distance and
    yaw, and velocity actuators on them take the forward speed (m/s) and the yaw rate (rad/s).
  -->
  <compiler angle="radian" autolimits="true"/>
  <!-- the velocity actuators' damping is integrated implicitly -->
  <option integrator="implicitfast"/>

  <default>
    <default class="pet">
      <joint damping="0.0002" armature="0.0001"/>
      <geom rgba="0.95 0.65 0.2 1"/>
      <site group="4" rgba="1 0 0 0.5"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
        <default class="wheel_visual">
          <geom type="cylinder" size="0.04 0.012" zaxis="0 1 0" rgba="0.15 0.15 0.15 1"/>
        </default>
      </default>
      <default class="collision">
        <geom group="3" density="0" rgba="0.6 0.6 0.9 0.5"/>
        <default class="wheel">
          <!-- an ellipsoid, not a cylinder: one contact, so turning in place does not chatter -->
          <geom type="ellipsoid" size="0.04 0.04 0.012" zaxis="0 1 0" mass="0.05"
            friction="1 0.01 0.001"/>
        </default>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="pet" pos="0 0 0.04" childclass="pet">
      <freejoint name="pet_root"/>
      <inertial pos="-0.03 0 0.005" mass="1.4" diaginertia="0.0039 0.0039 0.007"/>
      <!-- track: the showcase's camera, south of the pet and 2.5 m from it, 50 degrees below the
        horizon (the overview's angle), world axes held (build_scene): the pet about 50 px tall
        in a 640x480 frame, 2.5 m of the room round it in view -->
      <camera name="track" mode="trackcom" pos="0 -1.607 1.915" xyaxes="1 0 0 0 0.766 0.643"
        fovy="45"/>
      <camera name="chase" pos="-0.6 0 0.35" xyaxes="0 -1 0 0.36 0 0.93" fovy="60"/>
      <camera name="follow" mode="trackcom" pos="-0.8 -0.8 0.7"
        xyaxes="0.707 -0.707 0 0.372 0.372 0.851"/>

      <geom name="chassis_visual" class="visual" type="cylinder" size="0.1 0.025" pos="0 0 0.01"/>
      <geom name="lid_visual" class="visual" type="cylinder" size="0.085 0.004" pos="0 0 0.037"
        rgba="1 0.85 0.55 1"/>
      <geom name="bumper_visual" class="visual" type="box" size="0.012 0.075 0.0165"
        pos="0.105 0 0.0015" rgba="0.2 0.2 0.25 1"/>
      <geom name="caster_visual" class="visual" type="sphere" size="0.02" pos="-0.075 0 -0.02"
        rgba="0.7 0.7 0.7 1"/>
      <geom name="nose_visual" class="visual" type="sphere" size="0.012" pos="0.125 0 0.03"
        rgba="0.1 0.1 0.1 1"/>
      <geom name="eye_left_visual" class="visual" type="sphere" size="0.01" pos="0.075 0.04 0.04"
        rgba="0.05 0.05 0.05 1"/>
      <geom name="eye_right_visual" class="visual" type="sphere" size="0.01" pos="0.075 -0.04 0.04"
        rgba="0.05 0.05 0.05 1"/>

      <geom name="chassis" class="collision" type="cylinder" size="0.1 0.025" pos="0 0 0.01"/>
      <geom name="bumper" class="collision" type="box" size="0.012 0.075 0.0165" pos="0.105 0 0.0015"/>
      <geom name="caster" class="collision" type="sphere" size="0.02" pos="-0.075 0 -0.02"
        friction="0.01 0.001 0.0001" priority="1"/>

      <site name="origin" size="0.01"/>
      <site name="imu" pos="0 0 0.02" size="0.01"/>
      <site name="nose_left" pos="0.09 0.05 0.03" size="0.006"/>
      <site name="nose_right" pos="0.09 -0.05 0.03" size="0.006"/>
      <site name="nose_tip" pos="0.13 0 0.03" size="0.006"/>
      <site name="bumper" type="box" size="0.016 0.079 0.0205" pos="0.105 0 0.0015"/>

      <body name="left_wheel" pos="0 0.11 0">
        <joint name="left_wheel" axis="0 1 0"/>
        <geom name="left_wheel_visual" class="wheel_visual"/>
        <geom name="left_hub_visual" class="visual" type="box" size="0.028 0.0125 0.006"
          rgba="0.8 0.8 0.8 1"/>
        <geom name="left_wheel" class="wheel"/>
      </body>
      <body name="right_wheel" pos="0 -0.11 0">
        <joint name="right_wheel" axis="0 1 0"/>
        <geom name="right_wheel_visual" class="wheel_visual"/>
        <geom name="right_hub_visual" class="visual" type="box" size="0.028 0.0125 0.006"
          rgba="0.8 0.8 0.8 1"/>
        <geom name="right_wheel" class="wheel"/>
      </body>
    </body>
  </worldbody>

  <tendon>
    <!-- forward distance (m) = wheel radius * mean wheel angle -->
    <fixed name="forward">
      <joint joint="left_wheel" coef="0.02"/>
      <joint joint="right_wheel" coef="0.02"/>
    </fixed>
    <!-- yaw (rad) = wheel radius * (right - left) / track width (0.22 m) -->
    <fixed name="turn">
      <joint joint="left_wheel" coef="-0.18181818"/>
      <joint joint="right_wheel" coef="0.18181818"/>
    </fixed>
  </tendon>

  <actuator>
    <velocity name="forward" tendon="forward" kv="30" ctrlrange="-0.6 0.6" forcerange="-2 2"/>
    <velocity name="turn" tendon="turn" kv="2" ctrlrange="-4 4" forcerange="-0.4 0.4"/>
  </actuator>

  <sensor>
    <framepos name="pet_pos" objtype="site" objname="origin"/>
    <framequat name="pet_quat" objtype="site" objname="origin"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
    <jointvel name="left_wheel_vel" joint="left_wheel"/>
    <jointvel name="right_wheel_vel" joint="right_wheel"/>
    <framepos name="nose_left_pos" objtype="site" objname="nose_left"/>
    <framepos name="nose_right_pos" objtype="site" objname="nose_right"/>
    <framepos name="nose_tip_pos" objtype="site" objname="nose_tip"/>
    <touch name="bumper_touch" site="bumper"/>
  </sensor>

  <keyframe>
    <!-- at rest on the floor at the origin, facing +x (the scene pads the room's ball) -->
    <key name="home" qpos="0 0 0.04 1 0 0 0 0 0" ctrl="0 0"/>
  </keyframe>
</mujoco>
