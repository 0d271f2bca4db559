<!--
  Validation oscillator for trajsim: a mass on a spring riding on a base that
  follows a planned profile exactly. Hand-written MJCF; see
  scenarios/validation/oscillator.yaml and tests/sim/oscillator_test.cpp.

  base         slide "base" along x, driven by a force motor (unlimited): the
               controlled joint. 1.0e6 kg, a shaker table: the reaction of the
               1 kg mass moves it by ~1e-6 of the mass's own motion, so computed
               torque on this exact model makes it follow the reference to
               ~1e-8 m (the reaction is below what its feedback must correct).
  mass         1.0 kg on a passive slide "base_spring" along x relative to the
               base: x'' + 2 zeta w x' + w^2 x = -a_base(t), with stiffness
               k = m w^2 and damping c = 2 zeta m w. The model's own values are
               1 Hz, undamped (k = 39.47841760435743 N/m); scenarios set theirs
               with `compliance: {frequency_hz, damping_ratio}`.
  tool         the site on the mass: the metrics see x + base position.
  Both slides are horizontal: gravity does not load the spring (no static
  deflection), and nothing collides.
-->
<mujoco model="oscillator">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <!-- room for the joint limits and a few contacts; MuJoCo's default (500 rows, 100
       contacts) sizes a 10 MB arena that every new mjData clears -->
  <size njmax="100" nconmax="20"/>

  <default>
    <geom contype="0" conaffinity="0" group="2"/>
  </default>

  <worldbody>
    <body name="base">
      <joint name="base" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1e6" diaginertia="1e5 1e5 1e5"/>
      <geom name="table" type="box" size="0.2 0.1 0.01" pos="0 0 -0.03" rgba="0.5 0.5 0.55 1"/>

      <body name="mass">
        <joint name="base_spring" type="slide" axis="1 0 0" stiffness="39.47841760435743" damping="0"/>
        <inertial pos="0 0 0" mass="1.0" diaginertia="1e-4 1e-4 1e-4"/>
        <geom name="block" type="box" size="0.02 0.02 0.02" rgba="0.8 0.3 0.2 1"/>
        <site name="tool" size="0.005"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="base" joint="base" gear="1"/>
  </actuator>
</mujoco>
