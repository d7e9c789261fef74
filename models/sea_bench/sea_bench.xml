<mujoco model="sea_bench">
  <compiler angle="radian"/>

  <option timestep="0.0001" integrator="implicitfast">
    <flag diagexact="enable"/>
  </option>

  <default>
    <default class="sea">
      <geom contype="0" conaffinity="0" group="1" mass="0"/>
      <site size="0.004" group="4" rgba="0.9 0.9 0.2 1"/>

      <equality solref="0.0002" solimp="0.9999 0.9999"/>
      <default class="pin"/>
      <default class="housing">
        <geom type="box" rgba="0.35 0.37 0.4 1"/>
      </default>
      <default class="rotor">
        <joint axis="1 0 0"/>
        <geom type="cylinder" rgba="0.8 0.45 0.1 1"/>
      </default>
      <default class="screw">
        <geom type="cylinder" rgba="0.75 0.75 0.78 1"/>
      </default>
      <default class="nut">
        <joint type="slide" axis="1 0 0"/>
        <geom type="box" rgba="0.2 0.45 0.8 1"/>
      </default>
      <default class="spring">
        <joint type="slide" axis="1 0 0"/>
        <site group="0"/>

        <tendon width="0.006" rgba="0.95 0.8 0.15 1"/>
      </default>
      <default class="end_effector">
        <geom type="box" rgba="0.2 0.65 0.35 1"/>
      </default>
      <default class="load">
        <geom type="box" rgba="0.55 0.25 0.55 1"/>
      </default>
      <default class="rod_eye">
        <joint type="slide"/>
      </default>
      <default class="motor"/>
    </default>
  </default>

  <worldbody>
    <body name="housing" childclass="sea">
      <geom name="housing_base" class="housing" size="0.16 0.04 0.005" pos="0 0 -0.045"/>
      <geom name="housing_rear" class="housing" size="0.005 0.04 0.04" pos="-0.125 0 0"/>
      <geom name="housing_front" class="housing" size="0.005 0.04 0.04" pos="0.125 0 0"/>
      <geom name="guide_upper" class="screw" size="0.004 0.125" pos="0 0 0.03" zaxis="1 0 0"/>
      <geom name="guide_lower" class="screw" size="0.004 0.125" pos="0 0 -0.03" zaxis="1 0 0"/>
      <site name="spring_anchor" size="0.001" group="0" rgba="0.5 0.5 0.5 1"/>
    </body>
    <body name="rotor" childclass="sea" pos="-0.16 0 0">
      <inertial pos="0 0 0" mass="0.4" diaginertia="1.584410009207057e-05 1.584410009207057e-05 1.584410009207057e-05"/>
      <joint name="motor" class="rotor" damping="0.0029636446215383803"/>
      <geom name="motor_can" class="rotor" size="0.025 0.03" zaxis="1 0 0"/>
      <geom name="screw_shaft" class="screw" size="0.006 0.125" pos="0.16 0 0" zaxis="1 0 0"/>
      <geom name="motor_mark" class="rotor" size="0.031 0.003 0.02" type="box" rgba="0.1 0.1 0.1 1"/>
    </body>
    <body name="nut" childclass="sea">
      <inertial pos="0 0 0" mass="0.5" diaginertia="0.0001 0.0001 0.0001"/>
      <joint name="nut" class="nut" range="-0.1 0.1"/>
      <geom name="nut_platform" class="nut" size="0.01 0.035 0.04"/>
      <site name="nut_spring_upper" class="spring" pos="0.01 0 0.015"/>
      <site name="nut_spring_lower" class="spring" pos="0.01 0 -0.015"/>
      <site name="potentiometer" size="0.003" pos="0 0.036 0" group="0" rgba="0.5 0.5 0.5 1"/>
      <body name="end_effector" pos="0.06 0 0">
        <inertial pos="0 0 0" mass="0.3" diaginertia="0.0001 0.0001 0.0001"/>
        <joint name="spring" class="spring" stiffness="78900" range="-0.03 0.03"/>
        <geom name="ee_platform" class="end_effector" size="0.006 0.035 0.04"/>
        <geom name="ee_rod" class="end_effector" size="0.006 0.05" pos="0.05 0 0" zaxis="1 0 0" type="cylinder"/>
        <site name="ee_spring_upper" class="spring" pos="-0.006 0 0.015"/>
        <site name="ee_spring_lower" class="spring" pos="-0.006 0 -0.015"/>
        <site name="ee" size="0.002" group="0" rgba="0.5 0.5 0.5 1"/>
        <body name="load" pos="0.12 0 0">
          <inertial pos="0 0 0" mass="5" diaginertia="0.001 0.001 0.001"/>
          <geom name="load_block" class="load" size="0.02 0.03 0.03"/>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="ee">
      <joint joint="nut" coef="1"/>
      <joint joint="spring" coef="1"/>
    </fixed>
    <spatial name="spring_upper" class="spring">
      <site site="nut_spring_upper"/>
      <site site="ee_spring_upper"/>
    </spatial>
    <spatial name="spring_lower" class="spring">
      <site site="nut_spring_lower"/>
      <site site="ee_spring_lower"/>
    </spatial>
  </tendon>

  <equality>
    <joint name="screw" class="sea" joint1="nut" joint2="motor" polycoef="0 0.000477464829275686 0 0 0"/>
    <weld name="fixture" class="sea" body1="end_effector"/>
  </equality>

  <actuator>
    <motor name="motor" class="motor" joint="motor" ctrlrange="-2600 2600" gear="0.000477464829275686"/>
    <motor name="disturbance" joint="nut"/>
    <motor name="load_force" tendon="ee"/>
  </actuator>

  <sensor>
    <jointpos joint="spring" name="spring_pos"/>
    <jointvel joint="spring" name="spring_vel"/>
    <jointpos joint="nut" name="nut_pos"/>
    <jointvel joint="nut" name="nut_vel"/>
    <jointpos joint="motor" name="motor_pos"/>
    <jointvel joint="motor" name="motor_vel"/>

    <tendonpos tendon="ee" name="ee_pos"/>

    <tendonvel tendon="ee" name="ee_vel"/>
    <force site="ee" name="ee_force"/>

    <actuatorfrc actuator="motor" name="motor_force"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 0 0"/>
  </keyframe>
</mujoco>
