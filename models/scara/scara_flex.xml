<!--
  SCARA with flexible shoulder and elbow joints, hand-written MJCF for trajsim's
  settling-time comparisons.

  Everything physical is as models/scara/scara.xml (Cobra 600 class geometry,
  limits, masses, inertias, motor limits, velocity limits, armature, damping;
  see its header for the figures and our choices); tests/sim/compliance_test.cpp
  checks that this model with its springs undeflected has scara.xml's
  kinematics, mass matrix and gravity.

  Flexible joints (trajsim's convention, sim/include/trajsim/sim/robot.hpp):
  shoulder and elbow each become a rotor body carrying the motor's joint (the
  encoder side; armature = reflected rotor inertia, 0.2 and 0.05 kg·m², motor
  damping 1.0 and 0.5 N·m·s/rad as in scara.xml) and a torsional spring and
  damper on the same axis, "shoulder_spring" and "elbow_spring", carrying the
  link: the harmonic drives' flexsplines. The rotor bodies' 1e-6 kg is a
  placeholder MuJoCo requires of a moving body (the rotor's mass is part of the
  link masses). Quill and roll stay rigid (ball screw and a light flange).

  Spring stiffness and damping (our choice, overridden by scenarios'
  `compliance:`): shoulder 2.5e4 N·m/rad, 15 N·m·s/rad; elbow 8.0e3 N·m/rad,
  4 N·m·s/rad. The resulting natural frequencies are stated in
  scenarios/compliant/scara_flex_p2p.yaml.

  Kinematics with the springs undeflected are scara.xml's:
    x = a1 cos q1 + a2 cos(q1 + q2), y = a1 sin q1 + a2 sin(q1 + q2), z = d1 - q3;
  with deflections d1, d2 the link angles are q1 + d1 and q2 + d2. The "tool"
  site is on the flange, beyond both springs.
-->
<mujoco model="scara_flex">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <!-- room for the joint limits and a few contacts; MuJoCo's default (500 rows, 100
       contacts) sizes a 10 MB arena that every new mjData clears -->
  <size njmax="100" nconmax="20"/>

  <default>
    <geom contype="0" conaffinity="0" group="2" rgba="0.8 0.8 0.82 1"/>
  </default>

  <worldbody>
    <body name="base">
      <geom name="base_column" type="cylinder" size="0.09 0.1685" pos="0 0 0.1685"/>

      <!-- J1: shoulder motor (rotor side), on the base axis at the arm plane -->
      <body name="shoulder_rotor" pos="0 0 0.387">
        <joint name="shoulder" type="hinge" axis="0 0 1" limited="true"
               range="-1.8325957145940461 1.8325957145940461" armature="0.2" damping="1.0"/>
        <inertial pos="0 0 0" mass="1e-6" diaginertia="1e-9 1e-9 1e-9"/>

        <!-- J1 spring: the shoulder drive's flexspline -->
        <body name="link1">
          <joint name="shoulder_spring" type="hinge" axis="0 0 1" stiffness="25000" damping="15"/>
          <inertial pos="0.17 0 0" mass="9.0" diaginertia="0.0183 0.1275 0.1308"/>
          <geom name="link1_box" type="box" size="0.2 0.06 0.05" pos="0.1625 0 0"/>

          <!-- J2: elbow motor, a1 along x -->
          <body name="elbow_rotor" pos="0.325 0 0">
            <joint name="elbow" type="hinge" axis="0 0 1" limited="true"
                   range="-2.748893571891069 2.748893571891069" armature="0.05" damping="0.5"/>
            <inertial pos="0 0 0" mass="1e-6" diaginertia="1e-9 1e-9 1e-9"/>

            <!-- J2 spring -->
            <body name="link2">
              <joint name="elbow_spring" type="hinge" axis="0 0 1" stiffness="8000" damping="4"/>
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
