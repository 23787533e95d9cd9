<?xml version="1.0"?>
<!-- A small three-digit hand written for prosthesis_grasp's URDF importer tests (MIT, the
     project's own). It exercises what hand URDFs such as Prensilia's mia_hand_description use:
     package:// and relative mesh paths, a mesh in millimetres with a scale, primitive collisions
     (box, cylinder, sphere), collision spheres named collision_<finger>_tip, origins with rpy,
     non-z and default (x) joint axes, limits, damping, a fixed frame inside a finger, a mimic
     joint with a multiplier and an offset, and an inertia that breaks the triangle inequality
     (digit_b: ixx > iyy + izz). tests/test_hands.py states these figures again and checks the
     imported model against them. -->
<robot name="pg_test_hand">
  <link name="palm">
    <inertial>
      <origin xyz="0 0.05 -0.005" rpy="0 0 0.3"/>
      <mass value="0.3"/>
      <inertia ixx="3e-4" ixy="0" ixz="0" iyy="2e-4" iyz="0" izz="4e-4"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://pg_test_hand/meshes/palm_mm.stl" scale="0.001 0.001 0.001"/>
      </geometry>
    </visual>
    <visual>
      <origin xyz="0 -0.005 0"/>
      <geometry>
        <box size="0.05 0.01 0.03"/>
      </geometry>
    </visual>
    <collision name="collision_palm">
      <origin xyz="0 0.05 0"/>
      <geometry>
        <box size="0.08 0.1 0.03"/>
      </geometry>
    </collision>
  </link>

  <link name="digit_a">
    <inertial>
      <origin xyz="0 0.02 0"/>
      <mass value="0.02"/>
      <inertia ixx="3e-6" ixy="0" ixz="0" iyy="5e-7" iyz="0" izz="3e-6"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="../meshes/digit.obj"/>
      </geometry>
    </visual>
    <collision name="collision_a_body">
      <origin xyz="0 0.02 0" rpy="1.5707963 0 0"/>
      <geometry>
        <cylinder radius="0.007" length="0.04"/>
      </geometry>
    </collision>
    <collision name="collision_a_tip">
      <origin xyz="0 0.04 0.002"/>
      <geometry>
        <sphere radius="0.006"/>
      </geometry>
    </collision>
  </link>

  <link name="digit_b">
    <inertial>
      <origin xyz="0 0.02 0"/>
      <mass value="0.02"/>
      <inertia ixx="3e-6" ixy="0" ixz="0" iyy="5e-7" iyz="0" izz="2e-6"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://pg_test_hand/meshes/digit.stl"/>
      </geometry>
    </visual>
    <collision name="collision_b_tip">
      <origin xyz="0 0.04 0.002"/>
      <geometry>
        <sphere radius="0.006"/>
      </geometry>
    </collision>
  </link>

  <link name="thumb_base">
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
    <collision name="collision_thumb_base">
      <geometry>
        <sphere radius="0.008"/>
      </geometry>
    </collision>
  </link>

  <link name="thumb_sensor">
    <inertial>
      <mass value="0.002"/>
      <inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/>
    </inertial>
  </link>

  <link name="thumb_fle">
    <inertial>
      <origin xyz="0 0.02 0"/>
      <mass value="0.03"/>
      <inertia ixx="4e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="4e-6"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://pg_test_hand/meshes/digit.stl" scale="1 1.1 1"/>
      </geometry>
    </visual>
    <collision name="collision_thumb_tip">
      <origin xyz="0 0.045 0"/>
      <geometry>
        <sphere radius="0.009"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_a_fle" type="revolute">
    <origin xyz="0.025 0.1 0" rpy="0.1 -0.2 0.05"/>
    <parent link="palm"/>
    <child link="digit_a"/>
    <axis xyz="2 0 0"/>
    <limit lower="0" upper="1.5" effort="1.2" velocity="3.0"/>
    <dynamics damping="0.1"/>
  </joint>

  <joint name="j_b_fle" type="revolute">
    <origin xyz="-0.025 0.1 0" rpy="-0.1 -0.2 -0.05"/>
    <parent link="palm"/>
    <child link="digit_b"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5" effort="1.2" velocity="3.0"/>
    <dynamics damping="0.1"/>
    <mimic joint="j_a_fle" multiplier="0.8" offset="0.05"/>
  </joint>

  <joint name="j_thumb_opp" type="revolute">
    <origin xyz="0.04 0.03 0.01" rpy="0 0.4 0.2"/>
    <parent link="palm"/>
    <child link="thumb_base"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="0" effort="2.0" velocity="4.0"/>
    <dynamics damping="0.2"/>
  </joint>

  <joint name="j_thumb_sensor" type="fixed">
    <origin xyz="0.01 0.01 0" rpy="0.05 0 -0.1"/>
    <parent link="thumb_base"/>
    <child link="thumb_sensor"/>
  </joint>

  <!-- No <axis>: URDF's default, x. -->
  <joint name="j_thumb_fle" type="revolute">
    <origin xyz="0 0.012 0" rpy="0 0 -0.5"/>
    <parent link="thumb_sensor"/>
    <child link="thumb_fle"/>
    <limit lower="0" upper="1.2" effort="2.0" velocity="1.6"/>
  </joint>
</robot>
