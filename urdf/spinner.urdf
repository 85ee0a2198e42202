<?xml version="1.0"?>
<!--
  A spinner: a 0.5 kg payload on a 0.45 m horizontal steel rod, spun about the vertical axis
  by a velocity motor (docs/coupling.md, "Judging the motion"; `cargo run (release) example
  spinner`). SI units; world z up; gravity -z.

  base (fixed) - `spin` (continuous, about z; a velocity motor, target 0 rad/s: the example
  ramps it to 1 rev/s or 20 rad/s) - hub (1 kg, I_zz = 1e-2 kg·m²) - arm: a solid steel rod,
  r = 4 mm (A = 5.027e-5 m², I = 2.011e-10 m⁴), E = 200 GPa, G = 80 GPa, 0.45 m along the
  hub's +x (its base frame's +z), from the spin axis - payload: a 30 mm sphere of 0.5 kg
  (I = 2/5 m r² = 1.8e-4 kg·m²) whose centre is the rod's tip, held by the rod alone.

  The rod is weightless (weight="false"): the payload's steady force is then exactly
  m ω² r inwards and its weight m g upwards, r the payload centre's distance from the axis.
  Straight, the tip's stiffness is 3EI/L³ = 1324 N/m (the payload sags 3.7 mm; its bending
  mode on the rod is ≈ 8.2 Hz).
-->
<robot name="spinner" xmlns:rodchain="https://rodchain.dev/urdf/1">

  <link name="base">
    <inertial><origin xyz="0 0 -0.05"/><mass value="5"/>
      <inertia ixx="2e-2" ixy="0" ixz="0" iyy="2e-2" iyz="0" izz="2e-2"/></inertial>
    <visual><origin xyz="0 0 -0.05"/><geometry><cylinder radius="0.05" length="0.1"/></geometry></visual>
  </link>

  <link name="hub">
    <inertial><mass value="1"/>
      <inertia ixx="1e-2" ixy="0" ixz="0" iyy="1e-2" iyz="0" izz="1e-2"/></inertial>
    <visual><geometry><cylinder radius="0.03" length="0.04"/></geometry></visual>
  </link>
  <joint name="spin" type="continuous">
    <parent link="base"/><child link="hub"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
  </joint>

  <!-- the rod: its frame is the rod's base frame, +z along the hub's +x -->
  <link name="arm">
    <visual><origin xyz="0 0 0.225"/><geometry><cylinder radius="0.004" length="0.45"/></geometry></visual>
  </link>
  <joint name="arm_clamp" type="fixed">
    <parent link="hub"/><child link="arm"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <link name="payload">
    <inertial><mass value="0.5"/>
      <inertia ixx="1.8e-4" ixy="0" ixz="0" iyy="1.8e-4" iyz="0" izz="1.8e-4"/></inertial>
    <visual><geometry><sphere radius="0.03"/></geometry></visual>
  </link>
  <joint name="tip" type="fixed">
    <parent link="arm"/><child link="payload"/>
    <origin xyz="0 0 0.45" rpy="0 -1.5707963267948966 0"/>
  </joint>

  <rodchain:motor joint="spin" type="velocity" damping="5" target="0"/>

  <rodchain:flexible link="arm" youngs_modulus="200e9" shear_modulus="80e9" density="7850"
      model="auto" segments="40" weight="false">
    <rodchain:section radius="0.004"/>
  </rodchain:flexible>
</robot>
