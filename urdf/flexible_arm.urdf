<?xml version="1.0"?>
<!--
  A three-joint robot arm whose forearm is a flexible aluminium tube carrying a payload, with
  the rodchain URDF extension (docs/urdf-extension.md). SI units; world z up; gravity -z.

  base (fixed) - `yaw` (revolute about z) - turret - `shoulder` (revolute about y, 0.15 m up)
  - upper_arm (0.30 m along x, 1.5 kg) - `elbow` (revolute about y) - elbow_hub (0.3 kg)
  - forearm: a flexible tube, 0.40 m along the hub's x (its base frame's +z), outer diameter
  10 mm, wall 1 mm (A = 2.827e-5 m², I = 2.898e-10 m⁴, J = 5.796e-10 m⁴), E = 70 GPa,
  G = 26 GPa, ρ = 2700 kg/m³, with its own weight - payload (0.5 kg, a 30 mm sphere), clamped
  at the tube's straight end (the flexible link's child, held by the rod alone).

  Every joint has a position motor (ForceBased: N·m/rad, N·m·s/rad). The yaw axis is not
  parallel to the others, so the mechanism is spatial and model="auto" gives the tube the
  thin-extensible model. Straight, the tube's tip stiffness is 3EI/L³ = 951 N/m: the payload
  sags 5.6 mm under its weight; the forearm's first bending mode with the payload is
  √(951/0.5)/2π ≈ 6.9 Hz.
-->
<robot name="flexible_arm" xmlns:rodchain="https://rodchain.dev/urdf/1">

  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="5"/>
      <inertia ixx="2e-2" ixy="0" ixz="0" iyy="2e-2" iyz="0" izz="2e-2"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></visual>
  </link>

  <link name="turret">
    <inertial><origin xyz="0 0 0.075"/><mass value="1"/>
      <inertia ixx="3e-3" ixy="0" ixz="0" iyy="3e-3" iyz="0" izz="2e-3"/></inertial>
    <visual><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.04" length="0.15"/></geometry></visual>
  </link>
  <joint name="yaw" type="revolute">
    <parent link="base"/><child link="turret"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="3"/>
  </joint>

  <!-- 1.5 kg over 0.3 m: I = m L²/12 = 1.125e-2 about the centre -->
  <link name="upper_arm">
    <inertial><origin xyz="0.15 0 0"/><mass value="1.5"/>
      <inertia ixx="5e-4" ixy="0" ixz="0" iyy="1.125e-2" iyz="0" izz="1.125e-2"/></inertial>
    <visual><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.3"/></geometry></visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="turret"/><child link="upper_arm"/>
    <origin xyz="0 0 0.15"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>

  <link name="elbow_hub">
    <inertial><mass value="0.3"/>
      <inertia ixx="3e-4" ixy="0" ixz="0" iyy="3e-4" iyz="0" izz="3e-4"/></inertial>
    <visual><geometry><sphere radius="0.025"/></geometry></visual>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="elbow_hub"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="3"/>
  </joint>

  <!-- the flexible forearm: its frame is the rod's base frame, +z along the hub's +x -->
  <link name="forearm">
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.005" length="0.4"/></geometry></visual>
  </link>
  <joint name="forearm_clamp" type="fixed">
    <parent link="elbow_hub"/><child link="forearm"/>
    <origin xyz="0.02 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <!-- a 0.5 kg sphere of 30 mm radius: I = 2/5 m r² = 1.8e-4 -->
  <link name="payload">
    <inertial><mass value="0.5"/>
      <inertia ixx="1.8e-4" ixy="0" ixz="0" iyy="1.8e-4" iyz="0" izz="1.8e-4"/></inertial>
    <visual><geometry><sphere radius="0.03"/></geometry></visual>
  </link>
  <joint name="wrist" type="fixed">
    <parent link="forearm"/><child link="payload"/>
    <origin xyz="0 0 0.4" rpy="0 -1.5707963267948966 0"/>
  </joint>

  <rodchain:motor joint="yaw" type="position" stiffness="300" damping="15" target="0"/>
  <rodchain:motor joint="shoulder" type="position" stiffness="800" damping="40" target="0"/>
  <rodchain:motor joint="elbow" type="position" stiffness="400" damping="20" target="0"/>

  <rodchain:flexible link="forearm" youngs_modulus="70e9" shear_modulus="26e9" density="2700"
      model="auto" segments="40">
    <rodchain:section area="2.8274e-5" ixx="2.8981e-10" iyy="2.8981e-10" izz="5.7962e-10"/>
  </rodchain:flexible>
</robot>
