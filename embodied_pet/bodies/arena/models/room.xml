<mujoco model="room">
  <!--
    The default room: 4 m x 4 m centred at the origin, walls 0.25 m high with a sloped skirting at
    their foot, two food docks in the lower half (y < 0) and a light ball. Docks are flat, non-colliding pads: the pet drives onto
    them; the site `dock_N_zone` (radius 0.3 m) is the charging zone. Room size, docks, ball and
    interior obstacles are changed in code (embodied_pet/bodies/mujoco/models.py).
  -->
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="room">
      <geom rgba="0.8 0.8 0.8 1"/>
      <site group="4"/>
      <default class="wall">
        <geom type="box" rgba="0.55 0.5 0.45 1" friction="0.6 0.005 0.0001"/>
      </default>
      <default class="skirting">
        <geom type="box" rgba="0.62 0.57 0.5 1" friction="0.6 0.005 0.0001"/>
      </default>
      <default class="dock_pad">
        <geom type="cylinder" contype="0" conaffinity="0" density="0" rgba="0.25 0.7 0.35 1"/>
      </default>
      <default class="toy">
        <geom type="sphere" condim="6" priority="1" friction="0.25 0.005 0.006"/>
      </default>
    </default>
  </default>

  <asset>
    <texture name="floor" type="2d" builtin="checker" mark="edge" rgb1="0.82 0.8 0.76"
      rgb2="0.72 0.7 0.66" markrgb="0.6 0.58 0.55" width="200" height="200"/>
    <material name="floor" texture="floor" texuniform="true" texrepeat="2 2" reflectance="0.05"/>
    <texture name="ball" type="cube" builtin="checker" rgb1="0.9 0.15 0.15" rgb2="0.95 0.9 0.2"
      width="64" height="64"/>
    <material name="ball" texture="ball"/>
    <!-- the corners' coves (models/README.md): vertices relative to each corner -->
    <mesh name="cove_north_east" vertex="0.02 0.02 0.0624287 0.02 0.02 -0.02 -0.82 0.02 0 -0.82 0.02 -0.02 0.02 -0.82 0 0.02 -0.82 -0.02"/>
    <mesh name="cove_north_west" vertex="-0.02 0.02 0.0624287 -0.02 0.02 -0.02 -0.02 -0.82 0 -0.02 -0.82 -0.02 0.82 0.02 0 0.82 0.02 -0.02"/>
    <mesh name="cove_south_west" vertex="-0.02 -0.02 0.0624287 -0.02 -0.02 -0.02 0.82 -0.02 0 0.82 -0.02 -0.02 -0.02 0.82 0 -0.02 0.82 -0.02"/>
    <mesh name="cove_south_east" vertex="0.02 -0.02 0.0624287 0.02 -0.02 -0.02 0.02 0.82 0 0.02 0.82 -0.02 -0.82 -0.02 0 -0.82 -0.02 -0.02"/>
  </asset>

  <worldbody>
    <geom name="floor" class="room" type="plane" size="3 3 0.05" material="floor"/>
    <geom name="wall_north" class="wall" pos="0 2.025 0.125" size="2.05 0.025 0.125"/>
    <geom name="wall_south" class="wall" pos="0 -2.025 0.125" size="2.05 0.025 0.125"/>
    <geom name="wall_east" class="wall" pos="2.025 0 0.125" size="0.025 2.05 0.125"/>
    <geom name="wall_west" class="wall" pos="-2.025 0 0.125" size="0.025 2.05 0.125"/>
    <!-- the skirting: the floor rises 2 cm over the last 19 cm at each wall (a 6 degree slope),
      so a ball never rests against a wall or in a corner (models/README.md) -->
    <geom name="skirting_north" class="skirting" pos="0 1.9159 0.00110582" size="2 0.105723 0.01"
      zaxis="0 -0.104528 0.994522"/>
    <geom name="skirting_south" class="skirting" pos="0 -1.9159 0.00110582" size="2 0.105723 0.01"
      zaxis="0 0.104528 0.994522"/>
    <geom name="skirting_east" class="skirting" pos="1.9159 0 0.00110582" size="0.105723 2 0.01"
      zaxis="-0.104528 0 0.994522"/>
    <geom name="skirting_west" class="skirting" pos="-1.9159 0 0.00110582" size="0.105723 2 0.01"
      zaxis="0.104528 0 0.994522"/>
    <!-- in each corner a cove slopes down the diagonal at 6 degrees, from 5.9 cm in the corner to
      the floor 0.8 m along each wall, so a ball cannot settle in a corner either -->
    <geom name="cove_north_east" class="skirting" type="mesh" mesh="cove_north_east" pos="2 2 0"/>
    <geom name="cove_north_west" class="skirting" type="mesh" mesh="cove_north_west" pos="-2 2 0"/>
    <geom name="cove_south_west" class="skirting" type="mesh" mesh="cove_south_west" pos="-2 -2 0"/>
    <geom name="cove_south_east" class="skirting" type="mesh" mesh="cove_south_east" pos="2 -2 0"/>

    <body name="dock_0" pos="-1.3 -1.5 0" childclass="room">
      <geom name="dock_0_pad" class="dock_pad" size="0.3 0.002" pos="0 0 0.002"/>
      <geom name="dock_0_bowl" class="dock_pad" size="0.06 0.01" pos="0 0 0.014"
        rgba="0.9 0.9 0.85 1"/>
      <site name="dock_0_zone" type="cylinder" size="0.3 0.005" rgba="0.2 0.9 0.3 0.3"/>
    </body>
    <body name="dock_1" pos="1.3 -1.5 0" childclass="room">
      <geom name="dock_1_pad" class="dock_pad" size="0.3 0.002" pos="0 0 0.002"/>
      <geom name="dock_1_bowl" class="dock_pad" size="0.06 0.01" pos="0 0 0.014"
        rgba="0.9 0.9 0.85 1"/>
      <site name="dock_1_zone" type="cylinder" size="0.3 0.005" rgba="0.2 0.9 0.3 0.3"/>
    </body>

    <body name="ball" pos="0 1 0.08" childclass="room">
      <freejoint name="ball_root"/>
      <geom name="ball" class="toy" size="0.08" mass="0.07" material="ball"/>
    </body>
  </worldbody>
</mujoco>
