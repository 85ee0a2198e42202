<?xml version="1.0"?>
<!--
  A spatial rod scene with the rodchain URDF extension (docs/urdf-extension.md): a steel rod
  clamped upright on a stand, its tip clamped in a hand that a two-axis wrist turns. SI units;
  world z up; gravity -z.

  stand (fixed) - rod: steel, r = 1.5 mm, 0.4 m along +z from (0, 0, 0.1), with its weight;
  the stand's post carries the wrist 0.35 m above the rod's base, 0.05 m below the rod's
  straight tip: `wrist_pitch` (revolute about y) - knuckle - `wrist_roll` (revolute about z,
  the rod's axis) - hand (0.3 kg), a bracket whose frame at the wrist centre holds the rod's
  tip 0.05 m above it. Turning the roll twists the rod (GJ/L = 1.59 N·m/rad against the roll
  motor's 20 N·m/rad); turning the pitch swings the tip sideways and down on a 0.05 m arm and
  tilts it, so the rod bends (an arc towards the base: the rod need not stretch). The axes
  are not parallel, so model="auto" gives thin-extensible.
-->
<robot name="wrist_twist" xmlns:rodchain="https://rodchain.dev/urdf/1">

  <link name="stand">
    <inertial><origin xyz="0 0 0.05"/><mass value="10"/>
      <inertia ixx="5e-2" ixy="0" ixz="0" iyy="5e-2" iyz="0" izz="5e-2"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></visual>
  </link>

  <link name="rod">
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.0015" length="0.4"/></geometry></visual>
  </link>
  <joint name="rod_clamp" type="fixed">
    <parent link="stand"/><child link="rod"/><origin xyz="0 0 0.1"/>
  </joint>

  <!-- the knuckle between the two wrist joints: 0.1 kg. Its rotational inertia is 2e-3 kg·m²,
       not a 2 cm part's 2e-5: the statics do not depend on it, and rapier's projected
       Gauss-Seidel does not converge through so light a link between a loaded motor and the
       stand (with 2e-5 the roll settled at 1.225 rad instead of 1.3895 at 32 substeps × 8
       sweeps, 0.41 at 8 × 4; with 2e-3, 1.3895 at 32 × 8; see docs/urdf-extension.md). -->
  <link name="knuckle">
    <inertial><mass value="0.1"/>
      <inertia ixx="2e-3" ixy="0" ixz="0" iyy="2e-3" iyz="0" izz="2e-3"/></inertial>
  </link>
  <joint name="wrist_pitch" type="revolute">
    <parent link="stand"/><child link="knuckle"/>
    <origin xyz="0 0 0.45"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="2"/>
  </joint>

  <!-- the hand: 0.3 kg, its centre of mass 0.03 m above the wrist centre -->
  <link name="hand">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.3"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="6e-5"/></inertial>
    <visual><origin xyz="0 0 0.03"/><geometry><box size="0.04 0.04 0.06"/></geometry></visual>
  </link>
  <joint name="wrist_roll" type="revolute">
    <parent link="knuckle"/><child link="hand"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="20" velocity="2"/>
  </joint>

  <rodchain:motor joint="wrist_pitch" type="position" stiffness="30" damping="3" target="0"/>
  <rodchain:motor joint="wrist_roll" type="position" stiffness="20" damping="2" target="0"/>

  <rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" density="7850"
      model="auto" segments="40">
    <rodchain:tip type="clamp" link="hand" xyz="0 0 0.05"/>
  </rodchain:flexible>
</robot>
