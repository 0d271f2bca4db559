<!--
  SCARA with Adept Cobra 600-like geometry, hand-written MJCF for trajsim
  (the UR5 exercises the URDF importer; this model exercises the MJCF loader).

  Geometry (Cobra 600 class, published figures): arm plane at d1 = 0.387 m
  above the base, inner link a1 = 0.325 m, outer link a2 = 0.275 m (600 mm
  reach), 0.21 m quill stroke, a roll joint on the quill.
  Joint limits: shoulder +-105 deg, elbow +-157.5 deg, quill 0..0.21 m, roll
  +-360 deg (the Cobra 600's published ranges).

  Kinematics (the convention tests check to 1e-9 m):
    x = a1 cos q1 + a2 cos(q1 + q2)
    y = a1 sin q1 + a2 sin(q1 + q2)
    z = d1 - q3                        (q3 >= 0 extends the quill downwards)
    R_tool = Rz(q1 + q2 + q4) Rx(pi)   (tool z axis points down)
  The world frame is the base frame: z up through the shoulder axis, x along
  the stretched arm at q = 0. Shoulder, elbow and roll rotate about +z; the
  quill slides along -z; the "tool" site is the flange point on the quill.

  Masses and inertias (our choice, sized like a Cobra 600: ~41 kg robot, most
  of it in the static base, which is not modelled as it never moves):
    link1   9.0 kg  box 0.40 x 0.12 x 0.10 m, COM (0.17, 0, 0): the J2 motor
            at the elbow pulls the COM past mid-link.
            Ixx = m(wy²+wz²)/12 = 0.0183, Iyy = m(wx²+wz²)/12 = 0.1275,
            Izz = m(wx²+wy²)/12 = 0.1308 kg·m²
    link2   6.0 kg  box 0.35 x 0.10 x 0.12 m (J3/J4 drives inside), COM
            (0.15, 0, 0.03): Ixx 0.0122, Iyy 0.06845, Izz 0.06625 kg·m²
    quill   1.2 kg  solid cylinder r 0.01 m, L 0.35 m, COM 0.125 m above the
            flange point: Ixx = Iyy = m(3r²+L²)/12 = 0.01228, Izz = m r²/2 = 6e-5
    flange  0.3 kg  disc r 0.03 m, L 0.02 m, COM 0.01 m below the flange point:
            Ixx = Iyy = 7.75e-5, Izz = 1.35e-4 kg·m²
  Motor limits (our choice, sized for the 5.5 kg maximum payload):
    shoulder 80 N·m: ~4.3 kg·m² about J1 at full reach with payload, ~15 rad/s²
    elbow    30 N·m: ~0.73 kg·m² about J2 with payload, ~30 rad/s²
    quill   150 N:   holds 7 kg (quill, flange, payload) = 69 N plus ~10 m/s²
    roll      5 N·m: payload and flange inertia are small; ~100 rad/s² with margin
  Velocity limits (close to the Cobra 600's published joint speeds): 386 deg/s,
  720 deg/s, 1.1 m/s, 1200 deg/s.
  Armature (reflected rotor inertia, our choice for ~100:1 harmonic drives and a
  ball-screw quill): 0.2, 0.05 kg·m², 1.0 kg, 0.005 kg·m². Damping (our choice):
  1.0, 0.5 N·m·s/rad, 20 N·s/m, 0.05 N·m·s/rad.
-->
<mujoco model="scara">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <!-- room for the joint limits and a few contacts; MuJoCo's default (500 rows, 100
       contacts) sizes a 10 MB arena that every new mjData clears -->
  <size njmax="100" nconmax="20"/>

  <default>
    <geom contype="0" conaffinity="0" group="2" rgba="0.8 0.8 0.82 1"/>
  </default>

  <worldbody>
    <!-- static base column up to the arm plane -->
    <body name="base">
      <geom name="base_column" type="cylinder" size="0.09 0.1685" pos="0 0 0.1685"/>

      <!-- J1: shoulder, on the base axis at the arm plane -->
      <body name="link1" pos="0 0 0.387">
        <joint name="shoulder" type="hinge" axis="0 0 1" limited="true"
               range="-1.8325957145940461 1.8325957145940461" armature="0.2" damping="1.0"/>
        <inertial pos="0.17 0 0" mass="9.0" diaginertia="0.0183 0.1275 0.1308"/>
        <geom name="link1_box" type="box" size="0.2 0.06 0.05" pos="0.1625 0 0"/>

        <!-- J2: elbow, a1 along x -->
        <body name="link2" pos="0.325 0 0">
          <joint name="elbow" type="hinge" axis="0 0 1" limited="true"
                 range="-2.748893571891069 2.748893571891069" armature="0.05" damping="0.5"/>
          <inertial pos="0.15 0 0.03" mass="6.0" diaginertia="0.0122 0.06845 0.06625"/>
          <geom name="link2_box" type="box" size="0.175 0.05 0.06" pos="0.1375 0 0.06"/>

          <!-- J3: quill, a2 along x, sliding down -->
          <body name="quill" pos="0.275 0 0">
            <joint name="quill" type="slide" axis="0 0 -1" limited="true"
                   range="0 0.21" armature="1.0" damping="20"/>
            <inertial pos="0 0 0.125" mass="1.2" diaginertia="0.01228 0.01228 6e-5"/>
            <geom name="quill_shaft" type="cylinder" size="0.01 0.175" pos="0 0 0.125" rgba="0.6 0.6 0.6 1"/>

            <!-- J4: roll about the quill axis; the tool flange -->
            <body name="flange">
              <joint name="roll" type="hinge" axis="0 0 1" limited="true"
                     range="-6.283185307179586 6.283185307179586" armature="0.005" damping="0.05"/>
              <inertial pos="0 0 -0.01" mass="0.3" diaginertia="7.75e-5 7.75e-5 1.35e-4"/>
              <geom name="flange_disc" type="cylinder" size="0.03 0.01" pos="0 0 -0.01" rgba="0.3 0.3 0.3 1"/>
              <!-- Rx(pi): the tool z axis points down -->
              <site name="tool" quat="0 1 0 0" size="0.01"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="shoulder" joint="shoulder" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor name="elbow" joint="elbow" gear="1" ctrllimited="true" ctrlrange="-30 30"/>
    <motor name="quill" joint="quill" gear="1" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="roll" joint="roll" gear="1" ctrllimited="true" ctrlrange="-5 5"/>
  </actuator>

  <custom>
    <!-- velocity limits in [rad/s] or [m/s]: 386 deg/s, 720 deg/s, 1.1 m/s, 1200 deg/s -->
    <numeric name="velocity_limit:shoulder" data="6.736970912698112"/>
    <numeric name="velocity_limit:elbow" data="12.566370614359172"/>
    <numeric name="velocity_limit:quill" data="1.1"/>
    <numeric name="velocity_limit:roll" data="20.943951023931955"/>
  </custom>
</mujoco>
