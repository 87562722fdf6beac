<!--
  Embodied Perceptron robot: front-wheeled, rear-legged hybrid (docs/design.md section 5.1), about the
  size of a small dog: 0.44 m torso, 0.38 m hip height, 6.8 kg.

  Contract with the code (host/sim/robot_model.cpp checks all of it at load time):
  - body "torso" with a free joint;
  - hinge joints hip_l knee_l ankle_l hip_r knee_r ankle_r, axes chosen so that a positive angle
    is extension (hip: leg swings back; knee and ankle: the joint opens), zero = this drawing;
  - passive wheel hinges wheel_l wheel_r;
  - per leg 10 spatial tendons named <muscle>_<side> in the row order of docs/design.md 5.2,
    each routed from site <muscle>_<side>_origin (via <muscle>_<side>_via1/2 for bi-articular
    muscles) to <muscle>_<side>_insertion. Their length at qpos0 is the route length l(0) the exporter uses.
    The tendon user data is "row sign_hip sign_knee sign_ankle", the muscle's row of R and the
    sign pattern; the routing lengthens with a joint exactly where the sign is +1.
  The tendons carry no stiffness: muscle forces come from the body network (shared/body), applied
  as joint torques, so the tendons only measure geometry and show the muscles when rendered.

  Physics: 2.5 ms step (docs/design.md section 7.1: at most 2.5 ms; the control period is held over
  several steps). Joint damping 1 N m s/rad and armature 0.01 kg m^2 (about an AK80-6 rotor
  reflected through its 6:1 gear). No self-collision: robot geoms touch only the floor.
  <size> keeps mjData about 1 MB; the tests check that no stack or contact overflow occurs.
-->
<mujoco model="ep_wheel_leg">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0025" integrator="Euler"/>
  <size nstack="20000" nconmax="50" njmax="200" nuser_tendon="4"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <default>
    <joint damping="1" armature="0.01"/>
    <geom contype="2" conaffinity="1" condim="3" friction="1 0.005 0.0001" rgba="0.55 0.58 0.62 1"/>
    <site size="0.004" rgba="0.9 0.45 0.1 1"/>
    <tendon width="0.003" rgba="0.95 0.55 0.1 1"/>
    <default class="biarticular">
      <tendon rgba="0.85 0.35 0.05 1"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.02" mass="0.05" rgba="0.2 0.2 0.2 1"/>
    </default>
    <default class="wheel">
      <joint damping="0.005" armature="0"/>
      <geom type="cylinder" size="0.08 0.012" euler="1.5707963 0 0" mass="0.3" rgba="0.15 0.15 0.15 1"/>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512" rgb1="0.82 0.84 0.86" rgb2="0.7 0.72 0.74"/>
    <material name="grid" texture="grid" texrepeat="2 2" texuniform="true"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="grid" contype="1" conaffinity="2"/>

    <body name="torso" pos="0 0 0.383">
      <freejoint name="root"/>
      <geom name="torso" type="box" size="0.22 0.11 0.035" mass="4.5" rgba="0.25 0.4 0.6 1"/>
      <geom name="fork_l" type="capsule" fromto="0.2 0.11 0  0.2 0.11 -0.303" size="0.01" mass="0.1"/>
      <geom name="fork_r" type="capsule" fromto="0.2 -0.11 0  0.2 -0.11 -0.303" size="0.01" mass="0.1"/>
      <site name="hip_extensor_l_origin" pos="-0.15 0.135 -0.03"/>
      <site name="hip_flexor_l_origin" pos="-0.25 0.135 -0.03"/>
      <site name="hip_knee_extensor_l_origin" pos="-0.15 0.147 -0.03"/>
      <site name="hip_knee_flexor_l_origin" pos="-0.25 0.147 -0.03"/>
      <site name="hip_extensor_r_origin" pos="-0.15 -0.135 -0.03"/>
      <site name="hip_flexor_r_origin" pos="-0.25 -0.135 -0.03"/>
      <site name="hip_knee_extensor_r_origin" pos="-0.15 -0.123 -0.03"/>
      <site name="hip_knee_flexor_r_origin" pos="-0.25 -0.123 -0.03"/>

      <body name="wheel_l" pos="0.2 0.135 -0.303">
        <joint name="wheel_l" class="wheel" axis="0 1 0"/>
        <geom name="wheel_l" class="wheel"/>
      </body>
      <body name="wheel_r" pos="0.2 -0.135 -0.303">
        <joint name="wheel_r" class="wheel" axis="0 1 0"/>
        <geom name="wheel_r" class="wheel"/>
      </body>

      <!-- l leg. Leg-local frames: x forward, z up; sites sit in the sagittal plane. -->
      <body name="thigh_l" pos="-0.2 0.135 -0.03">
        <joint name="hip_l" axis="0 1 0" range="-1.0 1.0"/>
        <geom name="thigh_l" type="capsule" fromto="0 0 0  0.0513 0 -0.141" size="0.016" mass="0.5"/>
        <site name="hip_extensor_l_insertion" pos="0.0359 0 -0.0402"/>
        <site name="hip_flexor_l_insertion" pos="-0.0017 0 -0.0538"/>
        <site name="knee_extensor_l_origin" pos="0.0154 0 -0.1008"/>
        <site name="knee_flexor_l_origin" pos="0.053 0 -0.0872"/>
        <site name="hip_knee_extensor_l_via1" pos="0.0359 0.012 -0.0402"/>
        <site name="hip_knee_extensor_l_via2" pos="0.0154 0.012 -0.1008"/>
        <site name="hip_knee_flexor_l_via1" pos="-0.0017 0.012 -0.0538"/>
        <site name="hip_knee_flexor_l_via2" pos="0.053 0.012 -0.0872"/>
        <site name="knee_ankle_extensor_l_origin" pos="0.0154 -0.012 -0.1008"/>
        <site name="knee_ankle_flexor_l_origin" pos="0.053 -0.012 -0.0872"/>
        <body name="shank_l" pos="0.0513 0 -0.141">
          <joint name="knee_l" axis="0 -1 0" range="-1.0 0.8"/>
          <geom name="shank_l" type="capsule" fromto="0 0 0  -0.086 0 -0.123" size="0.013" mass="0.3"/>
          <site name="knee_extensor_l_insertion" pos="-0.0451 0 -0.0295"/>
          <site name="knee_flexor_l_via1" pos="0.0248 0 -0.0033"/>
          <site name="knee_flexor_l_insertion" pos="-0.0123 0 -0.0525"/>
          <site name="ankle_extensor_l_origin" pos="-0.0409 0 -0.0935"/>
          <site name="ankle_flexor_l_origin" pos="-0.0737 0 -0.0705"/>
          <site name="hip_knee_extensor_l_insertion" pos="-0.0451 0.012 -0.0295"/>
          <site name="hip_knee_flexor_l_via3" pos="0.0248 0.012 -0.0033"/>
          <site name="hip_knee_flexor_l_insertion" pos="-0.0123 0.012 -0.0525"/>
          <site name="knee_ankle_extensor_l_via1" pos="-0.0451 -0.012 -0.0295"/>
          <site name="knee_ankle_extensor_l_via2" pos="-0.0409 -0.012 -0.0935"/>
          <site name="knee_ankle_flexor_l_via1" pos="0.0248 -0.012 -0.0033"/>
          <site name="knee_ankle_flexor_l_via2" pos="-0.0737 -0.012 -0.0705"/>
          <body name="foot_l" pos="-0.086 0 -0.123">
            <joint name="ankle_l" axis="0 1 0" range="-0.8 0.6"/>
            <geom name="metatarsus_l" type="capsule" fromto="0 0 0  0.0122 0 -0.069" size="0.01" mass="0.1"/>
            <geom name="foot_l" class="foot" pos="0.0122 0 -0.069"/>
            <site name="ankle_extensor_l_insertion" pos="0.0267 0 -0.0359"/>
            <site name="ankle_flexor_l_via1" pos="-0.0244 0 0.0054"/>
            <site name="ankle_flexor_l_insertion" pos="-0.0127 0 -0.0429"/>
            <site name="knee_ankle_extensor_l_insertion" pos="0.0267 -0.012 -0.0359"/>
            <site name="knee_ankle_flexor_l_via3" pos="-0.0244 -0.012 0.0054"/>
            <site name="knee_ankle_flexor_l_insertion" pos="-0.0127 -0.012 -0.0429"/>
          </body>
        </body>
      </body>

      <!-- r leg. Leg-local frames: x forward, z up; sites sit in the sagittal plane. -->
      <body name="thigh_r" pos="-0.2 -0.135 -0.03">
        <joint name="hip_r" axis="0 1 0" range="-1.0 1.0"/>
        <geom name="thigh_r" type="capsule" fromto="0 0 0  0.0513 0 -0.141" size="0.016" mass="0.5"/>
        <site name="hip_extensor_r_insertion" pos="0.0359 0 -0.0402"/>
        <site name="hip_flexor_r_insertion" pos="-0.0017 0 -0.0538"/>
        <site name="knee_extensor_r_origin" pos="0.0154 0 -0.1008"/>
        <site name="knee_flexor_r_origin" pos="0.053 0 -0.0872"/>
        <site name="hip_knee_extensor_r_via1" pos="0.0359 0.012 -0.0402"/>
        <site name="hip_knee_extensor_r_via2" pos="0.0154 0.012 -0.1008"/>
        <site name="hip_knee_flexor_r_via1" pos="-0.0017 0.012 -0.0538"/>
        <site name="hip_knee_flexor_r_via2" pos="0.053 0.012 -0.0872"/>
        <site name="knee_ankle_extensor_r_origin" pos="0.0154 -0.012 -0.1008"/>
        <site name="knee_ankle_flexor_r_origin" pos="0.053 -0.012 -0.0872"/>
        <body name="shank_r" pos="0.0513 0 -0.141">
          <joint name="knee_r" axis="0 -1 0" range="-1.0 0.8"/>
          <geom name="shank_r" type="capsule" fromto="0 0 0  -0.086 0 -0.123" size="0.013" mass="0.3"/>
          <site name="knee_extensor_r_insertion" pos="-0.0451 0 -0.0295"/>
          <site name="knee_flexor_r_via1" pos="0.0248 0 -0.0033"/>
          <site name="knee_flexor_r_insertion" pos="-0.0123 0 -0.0525"/>
          <site name="ankle_extensor_r_origin" pos="-0.0409 0 -0.0935"/>
          <site name="ankle_flexor_r_origin" pos="-0.0737 0 -0.0705"/>
          <site name="hip_knee_extensor_r_insertion" pos="-0.0451 0.012 -0.0295"/>
          <site name="hip_knee_flexor_r_via3" pos="0.0248 0.012 -0.0033"/>
          <site name="hip_knee_flexor_r_insertion" pos="-0.0123 0.012 -0.0525"/>
          <site name="knee_ankle_extensor_r_via1" pos="-0.0451 -0.012 -0.0295"/>
          <site name="knee_ankle_extensor_r_via2" pos="-0.0409 -0.012 -0.0935"/>
          <site name="knee_ankle_flexor_r_via1" pos="0.0248 -0.012 -0.0033"/>
          <site name="knee_ankle_flexor_r_via2" pos="-0.0737 -0.012 -0.0705"/>
          <body name="foot_r" pos="-0.086 0 -0.123">
            <joint name="ankle_r" axis="0 1 0" range="-0.8 0.6"/>
            <geom name="metatarsus_r" type="capsule" fromto="0 0 0  0.0122 0 -0.069" size="0.01" mass="0.1"/>
            <geom name="foot_r" class="foot" pos="0.0122 0 -0.069"/>
            <site name="ankle_extensor_r_insertion" pos="0.0267 0 -0.0359"/>
            <site name="ankle_flexor_r_via1" pos="-0.0244 0 0.0054"/>
            <site name="ankle_flexor_r_insertion" pos="-0.0127 0 -0.0429"/>
            <site name="knee_ankle_extensor_r_insertion" pos="0.0267 -0.012 -0.0359"/>
            <site name="knee_ankle_flexor_r_via3" pos="-0.0244 -0.012 0.0054"/>
            <site name="knee_ankle_flexor_r_insertion" pos="-0.0127 -0.012 -0.0429"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <!-- l leg. user = "row sign_hip sign_knee sign_ankle" (docs/design.md section 5.2). -->
    <spatial name="hip_extensor_l" user="0 1 0 0">
      <site site="hip_extensor_l_origin"/><site site="hip_extensor_l_insertion"/>
    </spatial>
    <spatial name="knee_extensor_l" user="1 0 1 0">
      <site site="knee_extensor_l_origin"/><site site="knee_extensor_l_insertion"/>
    </spatial>
    <spatial name="ankle_extensor_l" user="2 0 0 1">
      <site site="ankle_extensor_l_origin"/><site site="ankle_extensor_l_insertion"/>
    </spatial>
    <spatial name="hip_knee_extensor_l" class="biarticular" user="3 1 1 0">
      <site site="hip_knee_extensor_l_origin"/><site site="hip_knee_extensor_l_via1"/>
      <site site="hip_knee_extensor_l_via2"/><site site="hip_knee_extensor_l_insertion"/>
    </spatial>
    <spatial name="hip_knee_flexor_l" class="biarticular" user="4 -1 -1 0">
      <site site="hip_knee_flexor_l_origin"/><site site="hip_knee_flexor_l_via1"/>
      <site site="hip_knee_flexor_l_via2"/><site site="hip_knee_flexor_l_via3"/>
      <site site="hip_knee_flexor_l_insertion"/>
    </spatial>
    <spatial name="knee_ankle_extensor_l" class="biarticular" user="5 0 1 1">
      <site site="knee_ankle_extensor_l_origin"/><site site="knee_ankle_extensor_l_via1"/>
      <site site="knee_ankle_extensor_l_via2"/><site site="knee_ankle_extensor_l_insertion"/>
    </spatial>
    <spatial name="knee_ankle_flexor_l" class="biarticular" user="6 0 -1 -1">
      <site site="knee_ankle_flexor_l_origin"/><site site="knee_ankle_flexor_l_via1"/>
      <site site="knee_ankle_flexor_l_via2"/><site site="knee_ankle_flexor_l_via3"/>
      <site site="knee_ankle_flexor_l_insertion"/>
    </spatial>
    <spatial name="hip_flexor_l" user="7 -1 0 0">
      <site site="hip_flexor_l_origin"/><site site="hip_flexor_l_insertion"/>
    </spatial>
    <spatial name="knee_flexor_l" user="8 0 -1 0">
      <site site="knee_flexor_l_origin"/><site site="knee_flexor_l_via1"/>
      <site site="knee_flexor_l_insertion"/>
    </spatial>
    <spatial name="ankle_flexor_l" user="9 0 0 -1">
      <site site="ankle_flexor_l_origin"/><site site="ankle_flexor_l_via1"/>
      <site site="ankle_flexor_l_insertion"/>
    </spatial>
    <!-- r leg. user = "row sign_hip sign_knee sign_ankle" (docs/design.md section 5.2). -->
    <spatial name="hip_extensor_r" user="0 1 0 0">
      <site site="hip_extensor_r_origin"/><site site="hip_extensor_r_insertion"/>
    </spatial>
    <spatial name="knee_extensor_r" user="1 0 1 0">
      <site site="knee_extensor_r_origin"/><site site="knee_extensor_r_insertion"/>
    </spatial>
    <spatial name="ankle_extensor_r" user="2 0 0 1">
      <site site="ankle_extensor_r_origin"/><site site="ankle_extensor_r_insertion"/>
    </spatial>
    <spatial name="hip_knee_extensor_r" class="biarticular" user="3 1 1 0">
      <site site="hip_knee_extensor_r_origin"/><site site="hip_knee_extensor_r_via1"/>
      <site site="hip_knee_extensor_r_via2"/><site site="hip_knee_extensor_r_insertion"/>
    </spatial>
    <spatial name="hip_knee_flexor_r" class="biarticular" user="4 -1 -1 0">
      <site site="hip_knee_flexor_r_origin"/><site site="hip_knee_flexor_r_via1"/>
      <site site="hip_knee_flexor_r_via2"/><site site="hip_knee_flexor_r_via3"/>
      <site site="hip_knee_flexor_r_insertion"/>
    </spatial>
    <spatial name="knee_ankle_extensor_r" class="biarticular" user="5 0 1 1">
      <site site="knee_ankle_extensor_r_origin"/><site site="knee_ankle_extensor_r_via1"/>
      <site site="knee_ankle_extensor_r_via2"/><site site="knee_ankle_extensor_r_insertion"/>
    </spatial>
    <spatial name="knee_ankle_flexor_r" class="biarticular" user="6 0 -1 -1">
      <site site="knee_ankle_flexor_r_origin"/><site site="knee_ankle_flexor_r_via1"/>
      <site site="knee_ankle_flexor_r_via2"/><site site="knee_ankle_flexor_r_via3"/>
      <site site="knee_ankle_flexor_r_insertion"/>
    </spatial>
    <spatial name="hip_flexor_r" user="7 -1 0 0">
      <site site="hip_flexor_r_origin"/><site site="hip_flexor_r_insertion"/>
    </spatial>
    <spatial name="knee_flexor_r" user="8 0 -1 0">
      <site site="knee_flexor_r_origin"/><site site="knee_flexor_r_via1"/>
      <site site="knee_flexor_r_insertion"/>
    </spatial>
    <spatial name="ankle_flexor_r" user="9 0 0 -1">
      <site site="ankle_flexor_r_origin"/><site site="ankle_flexor_r_via1"/>
      <site site="ankle_flexor_r_insertion"/>
    </spatial>
  </tendon>
</mujoco>
