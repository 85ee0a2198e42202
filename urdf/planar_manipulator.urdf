<?xml version="1.0"?>
<!--
  The 2-DOF compliant parallel manipulator of Chen, Zhang & Wang 2018, §5 (CZ18), with the
  rodchain URDF extension (docs/urdf-extension.md). SI units; world z up; the mechanism
  plane is x–z and every revolute axis is y, so model="auto" gives the rods the planar model.

  Two glass-fibre rods (r = 1 mm, l0 = 0.115 m) are clamped on a carriage (prismatic `feed`
  along z) at (0, ±0.02, 0) and pass through guides on a platform that a parallelogram of
  two cranks (r0 = 0.075 m) carries: q1 is driven, q2 and p1 are passive, and the loop is
  closed by <rodchain:loop_joint name="close">. At q1 = 0 each guide is h0 = 0.08 m above its
  clamp; in general, relative to its clamp, x = r0 sin q1 and z = h0 − r0 (1 − cos q1).
  The end effector rides on rod_left's free end beyond its guide (kinematic).

  No link has a <collision>: the links overlap and would collide in rapier; masses come
  from <inertial>, shapes for display from <visual>.
-->
<robot name="planar_manipulator" xmlns:rodchain="https://rodchain.dev/urdf/1">

  <link name="base">
    <inertial><origin xyz="0 0 -0.01"/><mass value="1"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><origin xyz="0 0 -0.01"/><geometry><box size="0.1 0.15 0.02"/></geometry></visual>
  </link>

  <!-- the carriage the rods are clamped on: fed along z -->
  <link name="carriage">
    <inertial><origin xyz="0 0 -0.005"/><mass value="0.2"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="1e-4"/></inertial>
    <visual><origin xyz="0 0 -0.005"/><geometry><box size="0.02 0.06 0.01"/></geometry></visual>
  </link>
  <joint name="feed" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="1000" velocity="1"/>
  </joint>

  <!-- the rods: each link frame is the rod's base frame (the rod runs along its +z) -->
  <link name="rod_left">
    <visual><origin xyz="0 0 0.0575"/><geometry><cylinder radius="0.001" length="0.115"/></geometry></visual>
  </link>
  <joint name="rod_left_clamp" type="fixed">
    <parent link="carriage"/><child link="rod_left"/><origin xyz="0 0.02 0"/>
  </joint>
  <link name="rod_right">
    <visual><origin xyz="0 0 0.0575"/><geometry><cylinder radius="0.001" length="0.115"/></geometry></visual>
  </link>
  <joint name="rod_right_clamp" type="fixed">
    <parent link="carriage"/><child link="rod_right"/><origin xyz="0 -0.02 0"/>
  </joint>

  <!-- the parallelogram: two cranks of r0 = 0.075 m, 0.05 kg each. Their rotational inertia
       is 1e-3 kg·m² about every axis, not a thin rod's 2.34e-5 (m r0²/12): the statics do not
       depend on it, and rapier's impulse joints need it. With the thin rod's value, rapier's
       projected Gauss–Seidel does not converge when the rods' ~20 N guide forces act on such
       light links with the centre of mass off the pivot: q1 settled at 0.195 instead of
       0.2999 for a 0.3 rad target (8 substeps × 4 sweeps), 0.279 at 32 × 16. With 1e-3 it
       settles at 0.2985 (8 × 4) and 0.2995 (32 × 8); see docs/urdf-extension.md. -->
  <link name="crank1">
    <inertial><origin xyz="0 0 0.0375"/><mass value="0.05"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><origin xyz="0 0 0.0375"/><geometry><cylinder radius="0.003" length="0.075"/></geometry></visual>
  </link>
  <joint name="q1" type="revolute">
    <parent link="base"/><child link="crank1"/>
    <origin xyz="0 0.05 0.005"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="100" velocity="10"/>
  </joint>
  <link name="crank2">
    <inertial><origin xyz="0 0 0.0375"/><mass value="0.05"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><origin xyz="0 0 0.0375"/><geometry><cylinder radius="0.003" length="0.075"/></geometry></visual>
  </link>
  <joint name="q2" type="revolute">
    <parent link="base"/><child link="crank2"/>
    <origin xyz="0.03 0.05 0.005"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="100" velocity="10"/>
  </joint>

  <!-- the platform (a 0.03 × 0.08 × 0.005 plate of 0.1 kg from p1 towards −y) -->
  <link name="platform">
    <inertial><origin xyz="0.015 -0.035 0"/><mass value="0.1"/>
      <inertia ixx="5.354e-5" ixy="0" ixz="0" iyy="7.708e-6" iyz="0" izz="6.083e-5"/></inertial>
    <visual><origin xyz="0.015 -0.035 0"/><geometry><box size="0.03 0.08 0.005"/></geometry></visual>
  </link>
  <joint name="p1" type="revolute">
    <parent link="crank1"/><child link="platform"/>
    <origin xyz="0 0 0.075"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="100" velocity="10"/>
  </joint>

  <!-- the end effector: free relative to the base (URDF `floating`); as the body carried at
       rod_left's end it is made kinematic and placed at that end every step -->
  <link name="end_effector">
    <inertial><mass value="0.01"/>
      <inertia ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" iyz="0" izz="1e-7"/></inertial>
    <visual><geometry><box size="0.01 0.01 0.01"/></geometry></visual>
  </link>
  <joint name="end_effector_free" type="floating">
    <parent link="base"/><child link="end_effector"/><origin xyz="0 0.02 0.115"/>
  </joint>

  <!-- rodchain: the loop, the drives, the rods -->
  <rodchain:loop_joint name="close" type="revolute" parent="crank2" child="platform">
    <origin xyz="0 0 0.075"/><axis xyz="0 1 0"/>
  </rodchain:loop_joint>

  <rodchain:motor joint="q1" type="position" stiffness="1e4" damping="100" target="0"/>
  <rodchain:motor joint="feed" type="position" stiffness="1e5" damping="1e3" target="0"/>

  <rodchain:flexible link="rod_left" youngs_modulus="56e9" shear_modulus="21.5e9" density="1900"
      model="auto" segments="50" weight="false">
    <rodchain:tip type="guide" link="platform" xyz="0 -0.03 0" rpy="0 0 0" total_length="0.115"
        carried="end_effector"/>
  </rodchain:flexible>
  <rodchain:flexible link="rod_right" youngs_modulus="56e9" shear_modulus="21.5e9" density="1900"
      model="auto" segments="50" weight="false">
    <rodchain:tip type="guide" link="platform" xyz="0 -0.07 0" rpy="0 0 0" total_length="0.115"/>
  </rodchain:flexible>
</robot>
