<!-- The Open-Source Leg (OSL, University of Michigan / opensourceleg.org), knee and ankle, as a
     MuJoCo model for legtune's virtual leg (src/sim). Sagittal plane: x forward, z up; every hinge
     turns about y, signed so that its angle follows legtune's conventions: global thigh angle
     flexion +, knee flexion +, ankle dorsiflexion +. SI units, angles in radians.

     These figures are device settings, read from this file (or from a file given to
     `legtune simulate --device-model`), never constants in code. Where each one comes from is
     listed in docs/simulation.md; the figures marked "estimate" there are not published and are
     stated with how they were estimated.

     The transmission figures in <custom> are reflected through the transmission when the model is
     loaded: joint armature = rotor_inertia * ratio^2 (0.12e-3 * 41.5^2 = 0.2067 kg m^2) and joint
     damping = motor_damping * ratio^2 (0.16e-3 * 41.5^2 = 0.2756 N m s/rad). The joints below
     therefore carry no armature or damping of their own. -->
<mujoco model="open_source_leg">
  <!-- fusestatic: the pylon and ankle assembly (no joints) are compiled into the shank's one
       rigid body, their masses and inertias summed by the compiler: the same physics (the benches'
       figures agree to 1e-13) with two bodies fewer to step. -->
  <compiler angle="radian" fusestatic="true"/>
  <!-- Physics at 1 kHz; the controller runs at 200 Hz on top (every 5th step). -->
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>
  <!-- At most two contacts (toe, heel) and two joint stops are ever active: a small arena keeps
       MuJoCo's per-run allocation and reset cheap. -->
  <size njmax="40" nconmax="8" nstack="20000"/>

  <custom>
    <!-- Actuators (per joint): transmission, rotor, and what the drive can deliver. -->
    <numeric name="knee_transmission_ratio" data="41.5"/>
    <numeric name="knee_rotor_inertia_kgm2" data="0.00012"/>
    <numeric name="knee_motor_damping_Nms_per_rad" data="0.00016"/>
    <numeric name="knee_peak_torque_Nm" data="145"/>
    <numeric name="knee_peak_speed_rad_s" data="6.13"/>
    <numeric name="ankle_transmission_ratio" data="41.5"/>
    <numeric name="ankle_rotor_inertia_kgm2" data="0.00012"/>
    <numeric name="ankle_motor_damping_Nms_per_rad" data="0.00016"/>
    <numeric name="ankle_peak_torque_Nm" data="145"/>
    <numeric name="ankle_peak_speed_rad_s" data="6.13"/>
    <!-- The user's side of the leg (normative adult, not the device): the hip's vertical
         excursion over a stride (peak to peak) shapes the documented hip-height trajectory used
         when none is given. The thigh length is the shank body's offset below (0.43 m). -->
    <numeric name="hip_height_excursion_m" data="0.04"/>
  </custom>

  <default>
    <!-- Joint stops: stiff but not rigid (10 ms time constant, critically damped). -->
    <joint solreflimit="0.01 1"/>
    <geom contype="0" conaffinity="0"/>
  </default>

  <worldbody>
    <!-- The ground: tilted to the task's incline when a bench runs. Only the foot touches it.
         mocap: a body of its own (not fused into the world), placed by the simulation. -->
    <body name="ground" mocap="true">
      <geom name="ground" type="plane" size="20 20 0.1" contype="1" conaffinity="1"/>
    </body>
    <!-- The thigh is driven kinematically: two stiff prescribed joints (hip height, thigh angle)
         with a large armature, so the shank's reaction hardly moves them (src/sim). -->
    <body name="pelvis" pos="0 0 0">
      <joint name="hip_height" type="slide" axis="0 0 1" armature="100"/>
      <inertial pos="0 0 0" mass="0.1" diaginertia="1e-3 1e-3 1e-3"/>
      <body name="thigh" pos="0 0 0">
        <joint name="thigh" type="hinge" axis="0 -1 0" armature="100"/>
        <inertial pos="0 0 -0.2" mass="0.1" diaginertia="1e-3 1e-3 1e-3"/>
        <!-- The knee axis, one thigh length (normative adult: 0.43 m) below the hip. -->
        <body name="shank" pos="0 0 -0.43">
          <joint name="knee" type="hinge" axis="0 1 0" limited="true" range="0 2.0944"/>
          <!-- Knee assembly (actuator, frame): 2.2455 kg, COM 0.059 m below the knee axis. -->
          <inertial pos="0 0 -0.059" mass="2.2455" diaginertia="0.0056 0.0056 0.0030"/>
          <!-- Tibial pylon: 0.063 kg, at mid-length between the two assemblies. -->
          <body name="pylon" pos="0 0 -0.2">
            <inertial pos="0 0 0" mass="0.063" diaginertia="0.00047 0.00047 0.00001"/>
          </body>
          <!-- Ankle assembly (actuator, frame): 1.739 kg, COM 0.045 m above the ankle axis. -->
          <body name="ankle_assembly" pos="0 0 -0.408">
            <inertial pos="0 0 0.045" mass="1.739" diaginertia="0.0043 0.0043 0.0023"/>
          </body>
          <!-- The ankle axis, 0.408 m below the knee axis. -->
          <body name="foot" pos="0 0 -0.408">
            <joint name="ankle" type="hinge" axis="0 -1 0" limited="true" range="-0.5236 0.5236"/>
            <!-- Foot (with its shell): 0.291 kg. -->
            <inertial pos="0.05 0 -0.03" mass="0.291" diaginertia="0.00134 0.00134 0.0005"/>
            <!-- Toe 0.19 m ahead of the ankle axis, heel 0.04 m behind, sole 0.055 m below: two
                 small contact spheres whose lowest points (foot level) are those two points. The
                 benches measure toe and heel clearance as each sphere's lowest point. -->
            <geom name="toe" type="sphere" size="0.01" pos="0.19 0 -0.045" contype="1"
                  conaffinity="1" friction="0.8 0.005 0.0001"/>
            <geom name="heel" type="sphere" size="0.01" pos="-0.04 0 -0.045" contype="1"
                  conaffinity="1" friction="0.8 0.005 0.0001"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
