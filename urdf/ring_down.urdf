<?xml version="1.0"?>
<!--
  A ring-down: a 0.3 kg payload on a 0.4 m aluminium cantilever, released from the straight
  rod under gravity (docs/coupling.md, "Judging the motion"; `cargo run (release) example
  ring_down`). SI units; world z up; gravity -z.

  clamp (the fixed root) - beam: a solid aluminium rod, r = 3 mm (A = 2.827e-5 m²,
  I = 6.362e-11 m⁴), E = 70 GPa, ν = 0.33 (G = E/(2(1 + ν)) = 26.32 GPa), 0.4 m along the
  world's +x (its base frame's +z) - payload: a 30 mm sphere of 0.3 kg
  (I = 2/5 m r² = 1.08e-4 kg·m²) whose centre is the rod's tip, held by the rod alone.

  The rod is weightless (weight="false"): the scene is the massless-rod model its reference
  is for. Its density is the metal's, 30.5 g of rod, which the model leaves out; a real rod
  would add about 33/140 of that to the payload (Rayleigh), 2.4 %, and lower f by 1.2 %.
  Straight, the tip's stiffness is 3EI/L³ = 208.7 N/m: the payload sags 14.1 mm under its
  weight and, released from the straight rod, rings about that sag at ≈ 4.19 Hz with
  ±14.1 mm, for ever (nothing in the scene dissipates).
-->
<robot name="ring_down" xmlns:rodchain="https://rodchain.dev/urdf/1">

  <link name="clamp">
    <visual><origin xyz="-0.02 0 0"/><geometry><box size="0.04 0.04 0.04"/></geometry></visual>
  </link>

  <!-- the rod: its frame is the rod's base frame, +z along the world's +x -->
  <link name="beam">
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.003" length="0.4"/></geometry></visual>
  </link>
  <joint name="beam_clamp" type="fixed">
    <parent link="clamp"/><child link="beam"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <link name="payload">
    <inertial><mass value="0.3"/>
      <inertia ixx="1.08e-4" ixy="0" ixz="0" iyy="1.08e-4" iyz="0" izz="1.08e-4"/></inertial>
    <visual><geometry><sphere radius="0.03"/></geometry></visual>
  </link>
  <joint name="tip" type="fixed">
    <parent link="beam"/><child link="payload"/>
    <origin xyz="0 0 0.4" rpy="0 -1.5707963267948966 0"/>
  </joint>

  <rodchain:flexible link="beam" youngs_modulus="70e9" shear_modulus="26.316e9" density="2700"
      model="auto" segments="40" weight="false">
    <rodchain:section radius="0.003"/>
  </rodchain:flexible>
</robot>
