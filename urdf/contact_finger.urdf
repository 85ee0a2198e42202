<?xml version="1.0"?>
<!--
  A flexible finger pressed onto a table and slid along it, using the rodchain URDF
  extension (docs/urdf-extension.md) and contact (docs/contact.md). SI units; world z up.

  The base carries the table: a box whose top is the plane z = 0 from x = 0.1 to 0.6 m (its
  <collision> becomes a fixed collider). A revolute knuckle (axis y, 0.15 m above the
  table, position motor) drives a rigid hub of 0.05 m along its +x; at the hub's end a
  steel finger (r = 1.5 mm, 0.25 m) is clamped along it, its end free, carrying its own
  weight. The finger's <collision> makes it collide with the world's colliders (the table).
  Positive knuckle angles lower the finger: its straight tip reaches the table at
  asin(0.15/0.3) = 0.524 rad, and at 0.75 rad the finger lies bent on the table, its tip
  slid outwards (frictionless contact). model="auto" gives the planar model.
-->
<robot name="contact_finger" xmlns:rodchain="https://rodchain.dev/urdf/1">

  <link name="base">
    <inertial><mass value="10"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><origin xyz="0 0 0.075"/><geometry><box size="0.04 0.04 0.15"/></geometry></visual>
    <collision><origin xyz="0.35 0 -0.01"/><geometry><box size="0.5 0.2 0.02"/></geometry></collision>
  </link>

  <!-- the hub: 0.2 kg over 0.05 m -->
  <link name="hub">
    <inertial><origin xyz="0.025 0 0"/><mass value="0.2"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <visual><origin xyz="0.025 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.008" length="0.05"/></geometry></visual>
  </link>
  <joint name="knuckle" type="revolute">
    <parent link="base"/><child link="hub"/>
    <origin xyz="0 0 0.15"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1.5" effort="50" velocity="5"/>
  </joint>

  <!-- the finger: its frame is the rod's base frame, +z along the hub -->
  <link name="finger">
    <visual><origin xyz="0 0 0.125"/><geometry><cylinder radius="0.0015" length="0.25"/></geometry></visual>
    <collision><origin xyz="0 0 0.125"/><geometry><cylinder radius="0.0015" length="0.25"/></geometry></collision>
  </link>
  <joint name="finger_clamp" type="fixed">
    <parent link="hub"/><child link="finger"/>
    <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <rodchain:motor joint="knuckle" type="position" stiffness="200" damping="5" target="0"/>

  <rodchain:flexible link="finger" youngs_modulus="200e9" shear_modulus="80e9" density="7850"
      model="auto" segments="30">
    <rodchain:tip type="free"/>
  </rodchain:flexible>
</robot>
