<?xml version="1.0"?>
<!--
  The experiment rig of CZ18 §4 with the rodchain URDF extension (docs/urdf-extension.md): a
  six-axis industrial arm whose flange, through a six-axis force/torque sensor, holds the tip
  of a 950 mm glass-fibre rod clamped on a stand. SI units; world z up; gravity -z.

  The rod (Table 1): r = 1 mm, L = 0.95 m, E = 56 GPa, G = 21.5 GPa, so A = πr² = 3.1416e-6 m²,
  I = πr⁴/4 = 7.854e-13 m⁴, J = πr⁴/2: EI = 0.04398 N·m², GJ = 0.03377 N·m², EA = 1.759e5 N
  (EA/L = 1.852e5 N/m). The paper gives no density and neglects the rod's weight; glass-fibre
  composite is 1.9 to 2.1 g/cm³, and ρ = 1900 kg/m³ gives 5.67 g (0.0556 N): the rod carries
  it here. It is clamped upright on a 0.2 m post at (1.1, 0, 0.2), base frame world-aligned.
  model="auto" gives thin-extensible (a clamp; the mechanism is spatial).

  The arm: approximate public dimensions of a 10 kg-class six-axis arm (KUKA KR 10 R900 sixx,
  the robot of the paper's rig): A2 0.400 m above the floor and 0.025 m ahead of A1; upper arm
  A2-A3 0.455 m; the forearm 0.035 m above A3, A3 to the wrist centre (A5) 0.420 m; wrist
  centre to flange 0.080 m. Zero coordinates: the upper arm vertical, the forearm and the
  flange's normal (the flange link's +x) along +x; every link frame world-aligned. Axes:
  a1 z, a2 y, a3 y, a4 x (the forearm's roll), a5 y, a6 x (the flange's roll). Links are
  simple shapes with round masses (column 10 kg, upper arm 7 kg, elbow 4 kg, forearm 3 kg,
  wrist 1 kg, flange with sensor and clamp 0.5 kg) and the inertias of such bodies, plus each
  drive's reflected rotor inertia J_m N² about its own joint axis (2, 2, 1, 0.1, 0.1 and
  0.05 kg·m² for a1 to a6, the order of a 1e-4 kg·m² servo rotor behind a 100:1 to 150:1
  gear): an arm's joint inertia is mostly its drives', and rapier's Gauss-Seidel converges
  badly through a link much lighter about its joint than the chain beyond it (a1 read 5 %
  off its statics with the column's bare 0.05 kg·m²). Statics do not depend on inertia.

  The sensor: an ATI Gamma SI-130-10 (Ø75.4 × 33.3 mm) between the flange and the rod clamp;
  its frame `ft_sensor` (an empty link, merged into the flange at load) sits on the sensor's
  tool face, 0.0333 m out along the flange normal, its z along that normal. The clamp holds
  the rod's tip 0.030 m beyond the sensor face, so the rod's tip frame is at 0.0633 m along
  the flange's x, its z (the rod's tangent, pointing into the clamp) along the flange's -x and
  its x along the flange's z: rpy = (0, -π/2, 0).

  At zero coordinates the tip is at (0.5883, 0, 0.89), 0.5117 m towards the robot and 0.69 m
  above the clamp, its tangent horizontal (-x): a 90° planar bend, chord 0.904 L, carrying
  0.14 N and 0.12 N·m. That is where the loader solves it.

  Motors (ForceBased position motors, N·m/rad and N·m·s/rad): stiffness k = I ω² for a
  servo bandwidth ω ≈ 40 to 70 rad/s (I ≈ 5.5, 5, 1.5, 0.1, 0.1, 0.05 kg·m² about a1 to a6 at
  the rig's poses), damping c = 2ζ√(kI) with ζ ≈ 0.3: critical damping multiplies rapier's
  f32 velocity noise (position jitter over a substep) into the motors' torques, which then
  read up to 1 % of a1's 0.47 N·m off its statics even averaged over seconds (measured at
  ζ = 1; 4e-4 at ζ = 0.3). The targets are the joint coordinates plus the static
  feed-forward τ/k, as a position-controlled robot's integral action would supply: without it
  the links' weights (up to 60 N·m on a2) would sag the flange by millimetres; rapier's
  ForceBased motors are also ~4 % softer than k at 60 Hz, which the example's controller
  integrates away. The targets below are that feed-forward at zero coordinates; the example
  `glass_fiber_rig` prints them (option `targets`), with the motor targets of the path's
  poses.
-->
<robot name="glass_fiber_rig" xmlns:rodchain="https://rodchain.dev/urdf/1">

  <!-- the floor: the arm's base (A1 housing) and the rod's stand, one fixed body -->
  <link name="floor">
    <inertial><mass value="100"/>
      <inertia ixx="10" ixy="0" ixz="0" iyy="10" iyz="0" izz="10"/></inertial>
    <visual><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.1" length="0.2"/></geometry></visual>
    <visual><origin xyz="1.1 0 0.1"/><geometry><box size="0.06 0.06 0.2"/></geometry></visual>
  </link>

  <!-- the column (A1-A2): 10 kg, a 0.2 m × 0.4 m block -->
  <link name="column">
    <inertial><origin xyz="0 0 0.25"/><mass value="10"/>
      <inertia ixx="0.12" ixy="0" ixz="0" iyy="0.12" iyz="0" izz="2.05"/></inertial>
    <visual><origin xyz="0 0 0.3"/><geometry><cylinder radius="0.08" length="0.2"/></geometry></visual>
  </link>
  <joint name="a1" type="revolute">
    <parent link="floor"/><child link="column"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.97" upper="2.97" effort="200" velocity="5"/>
  </joint>

  <!-- the upper arm (A2-A3, 0.455 m): 7 kg, I = m l²/12 = 0.12 about its centre -->
  <link name="upper_arm">
    <inertial><origin xyz="0 0 0.2275"/><mass value="7"/>
      <inertia ixx="0.125" ixy="0" ixz="0" iyy="2.125" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0 0 0.2275"/><geometry><box size="0.08 0.1 0.455"/></geometry></visual>
  </link>
  <joint name="a2" type="revolute">
    <parent link="column"/><child link="upper_arm"/>
    <origin xyz="0.025 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-1.9" upper="2.4" effort="200" velocity="5"/>
  </joint>

  <!-- the elbow housing (A3, with the A4 drive): 4 kg -->
  <link name="elbow">
    <inertial><origin xyz="0.04 0 0.035"/><mass value="4"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="1.02" iyz="0" izz="0.02"/></inertial>
    <visual><origin xyz="0.04 0 0.035"/><geometry><box size="0.14 0.12 0.12"/></geometry></visual>
  </link>
  <joint name="a3" type="revolute">
    <parent link="upper_arm"/><child link="elbow"/>
    <origin xyz="0 0 0.455"/><axis xyz="0 1 0"/>
    <limit lower="-2.1" upper="2.1" effort="100" velocity="5"/>
  </joint>

  <!-- the forearm (A4 to the wrist centre, 0.32 m of the 0.42 m): 3 kg -->
  <link name="forearm">
    <inertial><origin xyz="0.15 0 0"/><mass value="3"/>
      <inertia ixx="0.104" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial>
    <visual><origin xyz="0.16 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.32"/></geometry></visual>
  </link>
  <joint name="a4" type="revolute">
    <parent link="elbow"/><child link="forearm"/>
    <origin xyz="0.1 0 0.035"/><axis xyz="1 0 0"/>
    <limit lower="-3.05" upper="3.05" effort="50" velocity="6"/>
  </joint>

  <!-- the wrist (A5 to A6): 1 kg -->
  <link name="wrist">
    <inertial><origin xyz="0.03 0 0"/><mass value="1"/>
      <inertia ixx="2e-3" ixy="0" ixz="0" iyy="0.102" iyz="0" izz="2e-3"/></inertial>
    <visual><origin xyz="0.03 0 0"/><geometry><box size="0.07 0.07 0.07"/></geometry></visual>
  </link>
  <joint name="a5" type="revolute">
    <parent link="forearm"/><child link="wrist"/>
    <origin xyz="0.32 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.09" upper="2.09" effort="30" velocity="6"/>
  </joint>

  <!-- the flange with the sensor and the rod clamp: 0.5 kg, its frame on the flange face;
       a Ø75 mm disc's ½ m r² = 3.6e-4 about the normal, 4e-4 taken about every axis -->
  <link name="flange">
    <inertial><origin xyz="0.025 0 0"/><mass value="0.5"/>
      <inertia ixx="0.0504" ixy="0" ixz="0" iyy="4e-4" iyz="0" izz="4e-4"/></inertial>
    <visual><origin xyz="0.01665 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0377" length="0.0333"/></geometry></visual>
    <visual><origin xyz="0.0483 0 0"/><geometry><box size="0.03 0.02 0.02"/></geometry></visual>
  </link>
  <joint name="a6" type="revolute">
    <parent link="wrist"/><child link="flange"/>
    <origin xyz="0.08 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.05" upper="3.05" effort="20" velocity="6"/>
  </joint>

  <!-- the force/torque sensor's frame: z along the flange normal, on the sensor's tool face -->
  <link name="ft_sensor"/>
  <joint name="ft_sensor_mount" type="fixed">
    <parent link="flange"/><child link="ft_sensor"/>
    <origin xyz="0.0333 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <!-- the glass-fibre rod, clamped upright on the stand -->
  <link name="rod">
    <visual><origin xyz="0 0 0.475"/><geometry><cylinder radius="0.001" length="0.95"/></geometry></visual>
  </link>
  <joint name="rod_clamp" type="fixed">
    <parent link="floor"/><child link="rod"/>
    <origin xyz="1.1 0 0.2"/>
  </joint>

  <rodchain:motor joint="a1" type="position" stiffness="1e4" damping="140" target="0"/>
  <rodchain:motor joint="a2" type="position" stiffness="1e4" damping="135" target="-0.001610"/>
  <rodchain:motor joint="a3" type="position" stiffness="5e3" damping="50" target="-0.003223"/>
  <rodchain:motor joint="a4" type="position" stiffness="500" damping="4" target="0"/>
  <rodchain:motor joint="a5" type="position" stiffness="500" damping="4" target="-0.001902"/>
  <rodchain:motor joint="a6" type="position" stiffness="100" damping="1.3" target="0"/>

  <rodchain:flexible link="rod" youngs_modulus="56e9" shear_modulus="21.5e9" density="1900"
      model="auto" tolerance="1e-4">
    <rodchain:tip type="clamp" link="flange" xyz="0.0633 0 0" rpy="0 -1.5707963267948966 0"/>
  </rodchain:flexible>
</robot>
