<!--
  SCARA with a flexible forearm, hand-written MJCF for trajsim: a fast, light
  pick-and-place arm (as in die bonding) whose forearm bends in the arm plane
  while it carries the quill, the bond head and a payload (scenario `payload:`).

  Shoulder, elbow, quill, roll: motors, limits, armature and damping as
  models/scara/scara.xml (see its header), all rigid; link1 as there.

  Forearm (a2 = 0.275 m from the elbow axis to the quill axis, 6.0 kg as in
  scara.xml, our lumped-parameter choice):
    hub        rigid with the elbow output, 0 .. 0.035 m: 1.0 kg, box
               0.07 x 0.10 x 0.12 m centred on the elbow axis at z 0.03:
               Ixx = m(wy²+wz²)/12 = 2.0333e-3, Iyy = 1.6083e-3, Izz = 1.2417e-3 kg·m²
    beam       4 lumped segments of l = 0.06 m (0.035 .. 0.275 m), 0.8 kg each,
               box 0.06 x 0.08 x 0.10 m, COM at mid-segment:
               Ixx 1.0933e-3, Iyy 9.0667e-4, Izz 6.6667e-4 kg·m²
    housing    the J3/J4 drives, 1.8 kg, box 0.07 x 0.08 x 0.08 m, centred 0.045 m
               into the last segment and 0.04 m above the arm plane, welded to it:
               Ixx 1.92e-3, Iyy 1.695e-3, Izz 1.695e-3 kg·m²
  Each segment is joined to the one before (the first to the hub) by a hinge
  about z, "forearm_bend_1" .. "forearm_bend_4" at 0.035, 0.095, 0.155,
  0.215 m: in-plane bending only (vertical bending and torsion, excited by the
  quill's motion rather than by the arm's swing, are not modelled). A uniform
  beam of flexural rigidity EI discretized this way has hinge stiffness EI / l:
  the model's default 3000 N·m/rad per hinge is EI = 180 N·m², a light arm
  (scenarios set their own: `compliance:`). Damping 0.5 N·m·s/rad per hinge,
  about 1 % of critical for the first mode (our choice).

  Kinematics with the hinges straight are scara.xml's (the quill axis at a2 from
  the elbow); the "tool" site is on the flange, beyond every hinge.
-->
<mujoco model="scara_flexarm">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <!-- room for the joint limits and a few contacts; MuJoCo's default (500 rows, 100
       contacts) sizes a 10 MB arena that every new mjData clears -->
  <size njmax="100" nconmax="20"/>

  <default>
    <geom contype="0" conaffinity="0" group="2" rgba="0.8 0.8 0.82 1"/>
    <default class="bend">
      <joint type="hinge" axis="0 0 1" stiffness="3000" damping="0.5"/>
    </default>
    <default class="segment">
      <geom type="box" size="0.03 0.04 0.05" pos="0.03 0 0.03" rgba="0.75 0.78 0.85 1"/>
    </default>
  </default>

  <worldbody>
    <body name="base">
      <geom name="base_column" type="cylinder" size="0.09 0.1685" pos="0 0 0.1685"/>

      <!-- J1: shoulder, rigid link1 as scara.xml -->
      <body name="link1" pos="0 0 0.387">
        <joint name="shoulder" type="hinge" axis="0 0 1" limited="true"
               range="-1.8325957145940461 1.8325957145940461" armature="0.2" damping="1.0"/>
        <inertial pos="0.17 0 0" mass="9.0" diaginertia="0.0183 0.1275 0.1308"/>
        <geom name="link1_box" type="box" size="0.2 0.06 0.05" pos="0.1625 0 0"/>

        <!-- J2: elbow; the forearm hub -->
        <body name="link2" pos="0.325 0 0">
          <joint name="elbow" type="hinge" axis="0 0 1" limited="true"
                 range="-2.748893571891069 2.748893571891069" armature="0.05" damping="0.5"/>
          <inertial pos="0 0 0.03" mass="1.0" diaginertia="2.0333e-3 1.6083e-3 1.2417e-3"/>
          <geom name="hub_box" type="box" size="0.035 0.05 0.06" pos="0 0 0.03"/>

          <!-- the forearm beam: four segments, each hinged to the one before -->
          <body name="forearm_1" pos="0.035 0 0">
            <joint name="forearm_bend_1" class="bend"/>
            <inertial pos="0.03 0 0.03" mass="0.8" diaginertia="1.0933e-3 9.0667e-4 6.6667e-4"/>
            <geom name="forearm_1_box" class="segment"/>
            <body name="forearm_2" pos="0.06 0 0">
              <joint name="forearm_bend_2" class="bend"/>
              <inertial pos="0.03 0 0.03" mass="0.8" diaginertia="1.0933e-3 9.0667e-4 6.6667e-4"/>
              <geom name="forearm_2_box" class="segment"/>
              <body name="forearm_3" pos="0.06 0 0">
                <joint name="forearm_bend_3" class="bend"/>
                <inertial pos="0.03 0 0.03" mass="0.8" diaginertia="1.0933e-3 9.0667e-4 6.6667e-4"/>
                <geom name="forearm_3_box" class="segment"/>
                <body name="forearm_4" pos="0.06 0 0">
                  <joint name="forearm_bend_4" class="bend"/>
                  <inertial pos="0.03 0 0.03" mass="0.8" diaginertia="1.0933e-3 9.0667e-4 6.6667e-4"/>
                  <geom name="forearm_4_box" class="segment"/>

                  <!-- the J3/J4 drive housing, welded to the last segment -->
                  <body name="housing" pos="0.045 0 0.04">
                    <inertial pos="0 0 0" mass="1.8" diaginertia="1.92e-3 1.695e-3 1.695e-3"/>
                    <geom name="housing_box" type="box" size="0.035 0.04 0.04" rgba="0.4 0.4 0.45 1"/>
                  </body>

                  <!-- J3: quill, at a2 = 0.275 m from the elbow, sliding down -->
                  <body name="quill" pos="0.06 0 0">
                    <joint name="quill" type="slide" axis="0 0 -1" limited="true"
                           range="0 0.21" armature="1.0" damping="20"/>
                    <inertial pos="0 0 0.125" mass="1.2" diaginertia="0.01228 0.01228 6e-5"/>
                    <geom name="quill_shaft" type="cylinder" size="0.01 0.175" pos="0 0 0.125" rgba="0.6 0.6 0.6 1"/>

                    <!-- J4: roll about the quill axis; the tool flange (bond head) -->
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
