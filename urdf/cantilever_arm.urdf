<?xml version="1.0"?>
<!--
  A one-joint arm with a flexible forearm, using the rodchain URDF extension
  (docs/urdf-extension.md). SI units; world z up.

  A revolute shoulder (axis y, 0.1 m above the base, position motor) drives a rigid arm of
  0.3 m along its +x. At the arm's tip a steel rod (r = 1 mm, 0.2 m) is clamped along the
  arm (the clamp's rpy turns the rod's +z onto the arm's +x); its end is free and carries a
  0.5 N downward dead load, and the rod carries its own weight. The shoulder axis is y and
  the rod's base y axis is y, so model="auto" gives the planar model.
  Positive shoulder angles turn the arm about +y, i.e. lower its tip.
-->
<robot name="cantilever_arm" xmlns:rodchain="https://rodchain.dev/urdf/1">

  <link name="base">
    <inertial><mass value="1"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.05 0.05 0.1"/></geometry></visual>
  </link>

  <!-- the arm: 0.5 kg over 0.3 m (I = m L²/12 = 3.75e-3 about the centre) -->
  <link name="arm">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.5"/>
      <inertia ixx="2.5e-5" ixy="0" ixz="0" iyy="3.75e-3" iyz="0" izz="3.75e-3"/></inertial>
    <visual><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01" length="0.3"/></geometry></visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="5"/>
  </joint>

  <!-- the flexible forearm: its frame is the rod's base frame, +z along the arm -->
  <link name="forearm">
    <visual><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.001" length="0.2"/></geometry></visual>
  </link>
  <joint name="forearm_clamp" type="fixed">
    <parent link="arm"/><child link="forearm"/>
    <origin xyz="0.3 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <rodchain:motor joint="shoulder" type="position" stiffness="200" damping="5" target="0"/>

  <rodchain:flexible link="forearm" youngs_modulus="200e9" shear_modulus="80e9" density="7850"
      model="auto" segments="40">
    <rodchain:tip type="free" force="0 0 -0.5" frame="world"/>
  </rodchain:flexible>
</robot>
