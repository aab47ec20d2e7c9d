<mujoco model="disc">
  <!--
    A holonomic disc robot in a square room: the example of a body defined outside the package
    (examples/disc/body.py binds the paper's primitives to it).

    - The disc: a cylinder (radius 0.15 m) on two slide joints, x and y, driven by two velocity
      servos (no rotation: it moves in any direction without turning). Four nose sites on its
      top are where it smells; body.py reads their offsets from here.
    - The room: 3 m x 3 m, walls 0.25 m high, two food docks (flat pads; the site `dock_N` is
      the charging zone, radius 0.3 m) and a light ball on a free joint, the toy.
    body.py moves the walls, skirting, docks, cameras and floor for its other rooms and places the disc and
    the ball; what it simulated is the run folder's model.xml.

    Collision bits: the disc (1) touches walls (1) and the ball (3) but not the floor (2): it
    glides at a fixed height; the ball rolls on the floor.
  -->
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.01" integrator="implicitfast">
    <flag autoreset="disable"/>
  </option>

  <visual>
    <!-- the off-screen buffer: the largest video frame a run may ask for (1920x1080) -->
    <global offwidth="1920" offheight="1080"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.45 0.45 0.45" specular="0 0 0"/>
  </visual>

  <default>
    <geom contype="1" conaffinity="1" friction="0.1 0.005 0.0001"/>
    <default class="wall">
      <geom type="box" rgba="0.55 0.5 0.45 1"/>
    </default>
    <!-- the skirting and the corners' coves: only the ball touches them (the disc glides over) -->
    <default class="skirting">
      <geom type="box" rgba="0.62 0.57 0.5 1" contype="2" conaffinity="2"/>
    </default>
    <default class="pad">
      <geom type="cylinder" contype="0" conaffinity="0" density="0"/>
    </default>
    <default class="nose">
      <site type="sphere" size="0.018" rgba="0.15 0.15 0.15 1"/>
    </default>
  </default>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0"
      width="32" height="192"/>
    <texture name="floor" type="2d" builtin="checker" mark="edge" rgb1="0.82 0.8 0.76"
      rgb2="0.72 0.7 0.66" markrgb="0.6 0.58 0.55" width="200" height="200"/>
    <!-- one checker square is 0.25 m, a grid cell -->
    <material name="floor" texture="floor" texuniform="true" texrepeat="4 4" reflectance="0.05"/>
    <texture name="ball" type="cube" builtin="checker" rgb1="0.9 0.15 0.15" rgb2="0.95 0.9 0.2"
      width="64" height="64"/>
    <material name="ball" texture="ball"/>
    <!-- the corners' coves, vertices relative to each corner (embodied_pet.bodies.mujoco.skirting) -->
    <mesh name="cove_north_east" vertex="0.02 0.02 0.0624287 0.02 0.02 -0.02 -0.82 0.02 0 -0.82 0.02 -0.02 0.02 -0.82 0 0.02 -0.82 -0.02"/>
    <mesh name="cove_north_west" vertex="-0.02 0.02 0.0624287 -0.02 0.02 -0.02 -0.02 -0.82 0 -0.02 -0.82 -0.02 0.82 0.02 0 0.82 0.02 -0.02"/>
    <mesh name="cove_south_west" vertex="-0.02 -0.02 0.0624287 -0.02 -0.02 -0.02 0.82 -0.02 0 0.82 -0.02 -0.02 -0.02 0.82 0 -0.02 0.82 -0.02"/>
    <mesh name="cove_south_east" vertex="0.02 -0.02 0.0624287 0.02 -0.02 -0.02 0.02 0.82 0 0.02 0.82 -0.02 -0.82 -0.02 0 -0.82 -0.02 -0.02"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 5" dir="0 0 -1" cutoff="60" exponent="1" diffuse="0.6 0.6 0.6"
      castshadow="true"/>
    <!-- overview: the room from the south, 50 degrees down; top: straight down -->
    <camera name="overview" pos="0 -3.45 4.1" xyaxes="1 0 0 0 0.766 0.643" fovy="45"/>
    <camera name="top" pos="0 0.3 4.7" xyaxes="1 0 0 0 1 0" fovy="45"/>

    <geom name="floor" type="plane" size="2 2 0.05" material="floor" contype="2" conaffinity="2"/>
    <geom name="wall_north" class="wall" pos="0 1.525 0.125" size="1.55 0.025 0.125"/>
    <geom name="wall_south" class="wall" pos="0 -1.525 0.125" size="1.55 0.025 0.125"/>
    <geom name="wall_east" class="wall" pos="1.525 0 0.125" size="0.025 1.55 0.125"/>
    <geom name="wall_west" class="wall" pos="-1.525 0 0.125" size="0.025 1.55 0.125"/>
    <!-- the skirting: the floor rises 2 cm over the last 19 cm at each wall (6 degrees), and a
      cove slopes out of each corner, so the ball never rests against a wall or in a corner:
      without them a pushed ball settles in a corner and stays there -->
    <geom name="skirting_north" class="skirting" pos="0 1.4159 0.00110582" size="1.5 0.105723 0.01"
      zaxis="0 -0.104528 0.994522"/>
    <geom name="skirting_south" class="skirting" pos="0 -1.4159 0.00110582" size="1.5 0.105723 0.01"
      zaxis="0 0.104528 0.994522"/>
    <geom name="skirting_east" class="skirting" pos="1.4159 0 0.00110582" size="0.105723 1.5 0.01"
      zaxis="-0.104528 0 0.994522"/>
    <geom name="skirting_west" class="skirting" pos="-1.4159 0 0.00110582" size="0.105723 1.5 0.01"
      zaxis="0.104528 0 0.994522"/>
    <geom name="cove_north_east" class="skirting" type="mesh" mesh="cove_north_east" pos="1.5 1.5 0"/>
    <geom name="cove_north_west" class="skirting" type="mesh" mesh="cove_north_west" pos="-1.5 1.5 0"/>
    <geom name="cove_south_west" class="skirting" type="mesh" mesh="cove_south_west" pos="-1.5 -1.5 0"/>
    <geom name="cove_south_east" class="skirting" type="mesh" mesh="cove_south_east" pos="1.5 -1.5 0"/>

    <body name="dock_0" pos="-0.9 -0.9 0">
      <geom name="dock_0_pad" class="pad" size="0.3 0.002" pos="0 0 0.002" rgba="0.25 0.7 0.35 1"/>
      <geom name="dock_0_bowl" class="pad" size="0.06 0.01" pos="0 0 0.012" rgba="0.9 0.9 0.85 1"/>
      <site name="dock_0" type="cylinder" size="0.3 0.003" group="4"/>
    </body>
    <body name="dock_1" pos="0.9 -0.9 0">
      <geom name="dock_1_pad" class="pad" size="0.3 0.002" pos="0 0 0.002" rgba="0.25 0.7 0.35 1"/>
      <geom name="dock_1_bowl" class="pad" size="0.06 0.01" pos="0 0 0.012" rgba="0.9 0.9 0.85 1"/>
      <site name="dock_1" type="cylinder" size="0.3 0.003" group="4"/>
    </body>

    <body name="disc" pos="0 0 0.07">
      <joint name="x" type="slide" axis="1 0 0" damping="0.2"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0.2"/>
      <geom name="disc" type="cylinder" size="0.15 0.06" mass="2" rgba="0.95 0.65 0.2 1"/>
      <geom name="lid" class="pad" size="0.1 0.004" pos="0 0 0.062" rgba="0.98 0.85 0.55 1"/>
      <site name="nose_0" class="nose" pos="0.08 0 0.066"/>
      <site name="nose_1" class="nose" pos="0 0.08 0.066"/>
      <site name="nose_2" class="nose" pos="-0.08 0 0.066"/>
      <site name="nose_3" class="nose" pos="0 -0.08 0.066"/>
    </body>

    <body name="ball" pos="0 0.8 0.08">
      <freejoint name="ball"/>
      <geom name="ball" type="sphere" size="0.08" mass="0.07" condim="6" priority="1"
        friction="0.25 0.005 0.006" contype="3" conaffinity="3" material="ball"/>
    </body>
  </worldbody>

  <actuator>
    <!-- velocity servos, m/s: kv / mass = 50 /s, so the disc reaches a new speed in ~0.02 s -->
    <velocity name="vx" joint="x" kv="100" forcerange="-40 40" ctrlrange="-1 1"/>
    <velocity name="vy" joint="y" kv="100" forcerange="-40 40" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
