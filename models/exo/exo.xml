<mujoco model="exo">
  <compiler angle="radian"/>

  <option timestep="0.0001" integrator="implicitfast">
    <flag diagexact="enable"/>
  </option>

  <default>
    <default class="exo">
      <joint damping="0.1"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" rgba="0.6 0.62 0.66 1" mass="0"/>
      </default>
      <default class="sole">
        <geom contype="2" group="3" rgba="0.2 0.2 0.2 1" mass="0"/>
      </default>
      <default class="marker">
        <site size="0.006" group="4" rgba="0.9 0.2 0.2 1"/>
      </default>
    </default>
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
        <joint type="slide" solreflimit="0.0002" solimplimit="0.9999 0.9999" axis="1 0 0" limited="true"/>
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
    <default class="human">
      <joint damping="1"/>
      <geom contype="0" conaffinity="0" rgba="0.85 0.7 0.6 0.6" mass="0"/>
      <site group="4" rgba="0.2 0.8 0.8 1"/>
      <position ctrlrange="-3 3" forcerange="-200 200" kp="300" kv="15"/>
    </default>
    <default class="cuff">
      <joint type="slide" stiffness="10000" damping="100"/>
      <geom type="cylinder" contype="0" conaffinity="0" group="1" rgba="0.1 0.3 0.7 0.5" mass="0"/>
      <site group="4" rgba="0.2 0.2 0.9 1"/>

      <equality solref="0.0002" solimp="0.9999 0.9999"/>
    </default>
  </default>

  <worldbody>
    <body name="pelvis" childclass="exo" pos="0 0 1">
      <inertial pos="0 0 0.05" mass="6" fullinertia="0.052 0.052 0.09 0 0 0"/>
      <geom name="pelvis_frame" class="visual" size="0.06 0.15 0.03" pos="0 0 0.05" type="box"/>
      <site name="pelvis_origin" class="marker"/>
      <site name="hip_l_proximal_pin" class="marker" pos="-0.02 0.15500000000000003 0.25"/>
      <site name="hip_r_proximal_pin" class="marker" pos="-0.02 -0.15500000000000003 0.25"/>
      <camera name="track" xyaxes="1 0 0 0 0.1 1" pos="0 -2.6 -0.3" mode="trackcom"/>
      <body name="hip_l_housing" childclass="sea" pos="-0.02 0.15500000000000003 0.25" quat="0 0.797406285921863 -1.5473856539183383e-17 -0.6034428019061128">
        <inertial pos="0.08435353460288429 0 0" mass="0.6" diaginertia="0.0002 0.004 0.004"/>
        <joint name="hip_l_pin" class="pin" axis="4.9355801887191815e-17 1 0"/>
        <geom name="hip_l_housing_tube" class="housing" size="0.018 0.12653030190432646" pos="0.12653030190432646 0 0" zaxis="1 0 0" type="cylinder"/>
        <body name="hip_l_rotor" pos="0.02 0 0">
          <inertial pos="0 0 0" mass="0.4" diaginertia="1.584410009207057e-05 1.584410009207057e-05 1.584410009207057e-05"/>
          <joint name="hip_l_motor" class="rotor" ref="82.19950587686637" damping="0.0029636446215383803"/>
          <geom name="hip_l_motor_can" class="rotor" size="0.022 0.02" zaxis="1 0 0"/>
        </body>
        <body name="hip_l_nut" pos="0.22117844867628103 0 0">
          <inertial pos="0 0 0" mass="0.5" diaginertia="0.0001 0.0001 0.0001"/>
          <joint name="hip_l_nut" class="nut" range="-0.1 0.1" ref="0.03924737304004375"/>
          <geom name="hip_l_nut_platform" class="nut" size="0.008 0.025 0.025"/>
          <body name="hip_l_end_effector" pos="0.03 0 0">
            <inertial pos="0 0 0" mass="0.27" diaginertia="9.900000000000001e-05 9.900000000000001e-05 9.900000000000001e-05"/>
            <joint name="hip_l_spring" class="spring" stiffness="78900" range="-0.03 0.03"/>
            <geom name="hip_l_ee_rod" class="end_effector" size="0.006 0.015" pos="0.015 0 0" zaxis="1 0 0" type="cylinder"/>
            <site name="hip_l_ee"/>
            <body name="hip_l_rod_eye">
              <inertial pos="0 0 0" mass="0.03" diaginertia="1e-06 1e-06 1e-06"/>
              <joint name="hip_l_pin_axial" class="rod_eye" axis="4.9355801887191815e-17 1 0"/>
              <site name="hip_l_rod_end" pos="0.03 0 0"/>
            </body>
          </body>
        </body>
      </body>
      <body name="hip_r_housing" childclass="sea" pos="-0.02 -0.15500000000000003 0.25" quat="0 0.797406285921863 1.5473856539183383e-17 -0.6034428019061128">
        <inertial pos="0.08435353460288429 0 0" mass="0.6" diaginertia="0.0002 0.004 0.004"/>
        <joint name="hip_r_pin" class="pin" axis="-4.9355801887191815e-17 1 0"/>
        <geom name="hip_r_housing_tube" class="housing" size="0.018 0.12653030190432646" pos="0.12653030190432646 0 0" zaxis="1 0 0" type="cylinder"/>
        <body name="hip_r_rotor" pos="0.02 0 0">
          <inertial pos="0 0 0" mass="0.4" diaginertia="1.584410009207057e-05 1.584410009207057e-05 1.584410009207057e-05"/>
          <joint name="hip_r_motor" class="rotor" ref="82.19950587686637" damping="0.0029636446215383803"/>
          <geom name="hip_r_motor_can" class="rotor" size="0.022 0.02" zaxis="1 0 0"/>
        </body>
        <body name="hip_r_nut" pos="0.22117844867628103 0 0">
          <inertial pos="0 0 0" mass="0.5" diaginertia="0.0001 0.0001 0.0001"/>
          <joint name="hip_r_nut" class="nut" range="-0.1 0.1" ref="0.03924737304004375"/>
          <geom name="hip_r_nut_platform" class="nut" size="0.008 0.025 0.025"/>
          <body name="hip_r_end_effector" pos="0.03 0 0">
            <inertial pos="0 0 0" mass="0.27" diaginertia="9.900000000000001e-05 9.900000000000001e-05 9.900000000000001e-05"/>
            <joint name="hip_r_spring" class="spring" stiffness="78900" range="-0.03 0.03"/>
            <geom name="hip_r_ee_rod" class="end_effector" size="0.006 0.015" pos="0.015 0 0" zaxis="1 0 0" type="cylinder"/>
            <site name="hip_r_ee"/>
            <body name="hip_r_rod_eye">
              <inertial pos="0 0 0" mass="0.03" diaginertia="1e-06 1e-06 1e-06"/>
              <joint name="hip_r_pin_axial" class="rod_eye" axis="-4.9355801887191815e-17 1 0"/>
              <site name="hip_r_rod_end" pos="0.03 0 0"/>
            </body>
          </body>
        </body>
      </body>
      <body name="human_pelvis" childclass="human">
        <inertial pos="0 0 0.05" mass="10.649999999999999" diaginertia="0.1 0.1 0.1"/>
        <geom name="human_pelvis_geom" size="0.08 0.13 0.07" pos="0 0 0.05" type="box"/>
        <body name="human_thigh_l" pos="0 0.085 0">
          <inertial pos="0 0 -0.18564874999999997" mass="7.5" diaginertia="0.14383831079296877 0.14383831079296877 0.013786992187499998"/>
          <joint name="human_hip_l" range="-0.5489999999999999 1.945" axis="0 -1 0"/>
          <geom name="human_thigh_l_geom" size="0.05" fromto="0 0 -0.03 0 0 -0.39874999999999994" type="capsule"/>
          <site name="human_thigh_l_cuff" pos="0 0 -0.2145"/>
          <body name="human_shank_l" pos="0 0 -0.429">
            <inertial pos="0 0 -0.1864065" mass="3.4875" diaginertia="0.05894872467198749 0.05894872467198749 0.006463392468750001"/>
            <joint name="human_knee_l" range="-0.2 2.294" axis="0 1 0"/>
            <geom name="human_shank_l_geom" size="0.05" fromto="0 0 -0.03 0 0 -0.40049999999999997" type="capsule"/>
            <site name="human_shank_l_cuff" pos="0 0 -0.2155"/>
            <body name="human_foot_l" pos="0 0 -0.431">
              <inertial pos="0.07300000000000001 0 -0.04095" mass="1.0875000000000001" diaginertia="0.0007694715000000001 0.017361200718749997 0.017361200718749997"/>
              <joint name="human_ankle_l" range="-0.9850000000000001 0.636" axis="0 -1 0"/>
              <geom name="human_foot_l_geom" size="0.133 0.048125 0.022750000000000003" pos="0.07300000000000001 0 -0.04095" type="box"/>
              <site name="human_foot_l_cuff" pos="0.07 0 -0.03"/>
            </body>
          </body>
        </body>
        <body name="human_thigh_r" pos="0 -0.085 0">
          <inertial pos="0 0 -0.18564874999999997" mass="7.5" diaginertia="0.14383831079296877 0.14383831079296877 0.013786992187499998"/>
          <joint name="human_hip_r" range="-0.5489999999999999 1.945" axis="0 -1 0"/>
          <geom name="human_thigh_r_geom" size="0.05" fromto="0 0 -0.03 0 0 -0.39874999999999994" type="capsule"/>
          <site name="human_thigh_r_cuff" pos="0 0 -0.2145"/>
          <body name="human_shank_r" pos="0 0 -0.429">
            <inertial pos="0 0 -0.1864065" mass="3.4875" diaginertia="0.05894872467198749 0.05894872467198749 0.006463392468750001"/>
            <joint name="human_knee_r" range="-0.2 2.294" axis="0 1 0"/>
            <geom name="human_shank_r_geom" size="0.05" fromto="0 0 -0.03 0 0 -0.40049999999999997" type="capsule"/>
            <site name="human_shank_r_cuff" pos="0 0 -0.2155"/>
            <body name="human_foot_r" pos="0 0 -0.431">
              <inertial pos="0.07300000000000001 0 -0.04095" mass="1.0875000000000001" diaginertia="0.0007694715000000001 0.017361200718749997 0.017361200718749997"/>
              <joint name="human_ankle_r" range="-0.9850000000000001 0.636" axis="0 -1 0"/>
              <geom name="human_foot_r_geom" size="0.133 0.048125 0.022750000000000003" pos="0.07300000000000001 0 -0.04095" type="box"/>
              <site name="human_foot_r_cuff" pos="0.07 0 -0.03"/>
            </body>
          </body>
        </body>
      </body>
      <body name="thigh_l" pos="0 0.085 0">
        <inertial pos="0 0 -0.2145" mass="2.5" fullinertia="0.0383 0.0383 0.002 0 0 0"/>
        <joint name="hip_l" range="-0.349 1.745" axis="0 -1 0"/>
        <geom name="thigh_l_upright" class="visual" size="0.02 0.0075 0.2145" pos="0 0.06 -0.2145" type="box"/>
        <site name="thigh_l_origin" class="marker"/>
        <site name="hip_l_distal_pin" class="marker" pos="0.0564 0.07 -0.0206"/>
        <site name="knee_l_proximal_pin" class="marker" pos="-0.03 0.07 -0.129"/>
        <body name="knee_l_housing" childclass="sea" pos="-0.03 0.07 -0.129" quat="0.7071067811865476 0 0.7071067811865475 0">
          <inertial pos="0.10559999999999999 0 0" mass="0.6" diaginertia="0.0002 0.004 0.004"/>
          <joint name="knee_l_pin" class="pin" axis="0 1 0"/>
          <geom name="knee_l_housing_tube" class="housing" size="0.018 0.15839999999999999" pos="0.15839999999999999 0 0" zaxis="1 0 0" type="cylinder"/>
          <body name="knee_l_rotor" pos="0.02 0 0">
            <inertial pos="0 0 0" mass="0.4" diaginertia="1.584410009207057e-05 1.584410009207057e-05 1.584410009207057e-05"/>
            <joint name="knee_l_motor" class="rotor" ref="105.70301412006174" damping="0.0029636446215383803"/>
            <geom name="knee_l_motor_can" class="rotor" size="0.022 0.02" zaxis="1 0 0"/>
          </body>
          <body name="knee_l_nut" pos="0.2919999999999999 0 0">
            <inertial pos="0 0 0" mass="0.5" diaginertia="0.0001 0.0001 0.0001"/>
            <joint name="knee_l_nut" class="nut" range="-0.1 0.1" ref="0.050469471590760706"/>
            <geom name="knee_l_nut_platform" class="nut" size="0.008 0.025 0.025"/>
            <body name="knee_l_end_effector" pos="0.03 0 0">
              <inertial pos="0 0 0" mass="0.27" diaginertia="9.900000000000001e-05 9.900000000000001e-05 9.900000000000001e-05"/>
              <joint name="knee_l_spring" class="spring" stiffness="78900" range="-0.03 0.03"/>
              <geom name="knee_l_ee_rod" class="end_effector" size="0.006 0.015" pos="0.015 0 0" zaxis="1 0 0" type="cylinder"/>
              <site name="knee_l_ee"/>
              <body name="knee_l_rod_eye">
                <inertial pos="0 0 0" mass="0.03" diaginertia="1e-06 1e-06 1e-06"/>
                <joint name="knee_l_pin_axial" class="rod_eye" axis="0 1 0"/>
                <site name="knee_l_rod_end" pos="0.03 0 0"/>
              </body>
            </body>
          </body>
        </body>
        <body name="cuff_thigh_l" childclass="cuff" pos="0 0 -0.2145">
          <inertial pos="0 0 0" mass="0.05" diaginertia="1e-05 1e-05 1e-05"/>
          <joint name="cuff_thigh_l_x" axis="1 0 0"/>
          <joint name="cuff_thigh_l_z"/>
          <joint name="cuff_thigh_l_y" axis="0 1 0"/>
          <geom name="cuff_thigh_l_strap" size="0.06 0.012"/>
          <site name="cuff_thigh_l_pin"/>
        </body>
        <body name="shank_l" pos="0 0 -0.429">
          <inertial pos="0 0 -0.2155" mass="1.8" fullinertia="0.0279 0.0279 0.0015 0 0 0"/>
          <joint name="knee_l" range="0 2.094" axis="0 1 0"/>
          <geom name="shank_l_upright" class="visual" size="0.0175 0.0075 0.2155" pos="0 0.06 -0.2155" type="box"/>
          <site name="shank_l_origin" class="marker"/>
          <site name="knee_l_distal_pin" class="marker" pos="-0.03 0.07 -0.052"/>
          <site name="ankle_l_proximal_pin" class="marker" pos="-0.04 0.07 -0.131"/>
          <body name="ankle_l_housing" childclass="sea" pos="-0.04 0.07 -0.131" quat="0 -0.685165313167284 0 0.7283875984888661">
            <inertial pos="0.09329428921429221 0 0" mass="0.6" diaginertia="0.0002 0.004 0.004"/>
            <joint name="ankle_l_pin" class="pin" axis="0 1 0"/>
            <geom name="ankle_l_housing_tube" class="housing" size="0.018 0.1399414338214383" pos="0.1399414338214383 0 0" zaxis="1 0 0" type="cylinder"/>
            <body name="ankle_l_rotor" pos="0.02 0 0">
              <inertial pos="0 0 0" mass="0.4" diaginertia="1.584410009207057e-05 1.584410009207057e-05 1.584410009207057e-05"/>
              <joint name="ankle_l_motor" class="rotor" ref="21.61898062662373" damping="0.0029636446215383803"/>
              <geom name="ankle_l_motor_can" class="rotor" size="0.022 0.02" zaxis="1 0 0"/>
            </body>
            <body name="ankle_l_nut" pos="0.2509809640476407 0 0">
              <inertial pos="0 0 0" mass="0.5" diaginertia="0.0001 0.0001 0.0001"/>
              <joint name="ankle_l_nut" class="nut" range="-0.1 0.1" ref="0.010322302894005264"/>
              <geom name="ankle_l_nut_platform" class="nut" size="0.008 0.025 0.025"/>
              <body name="ankle_l_end_effector" pos="0.03 0 0">
                <inertial pos="0 0 0" mass="0.27" diaginertia="9.900000000000001e-05 9.900000000000001e-05 9.900000000000001e-05"/>
                <joint name="ankle_l_spring" class="spring" stiffness="78900" range="-0.03 0.03"/>
                <geom name="ankle_l_ee_rod" class="end_effector" size="0.006 0.015" pos="0.015 0 0" zaxis="1 0 0" type="cylinder"/>
                <site name="ankle_l_ee"/>
                <body name="ankle_l_rod_eye">
                  <inertial pos="0 0 0" mass="0.03" diaginertia="1e-06 1e-06 1e-06"/>
                  <joint name="ankle_l_pin_axial" class="rod_eye" axis="0 1 0"/>
                  <site name="ankle_l_rod_end" pos="0.03 0 0"/>
                </body>
              </body>
            </body>
          </body>
          <body name="cuff_shank_l" childclass="cuff" pos="0 0 -0.2155">
            <inertial pos="0 0 0" mass="0.05" diaginertia="1e-05 1e-05 1e-05"/>
            <joint name="cuff_shank_l_x" axis="1 0 0"/>
            <joint name="cuff_shank_l_z"/>
            <joint name="cuff_shank_l_y" axis="0 1 0"/>
            <geom name="cuff_shank_l_strap" size="0.06 0.012"/>
            <site name="cuff_shank_l_pin"/>
          </body>
          <body name="foot_l" pos="0 0 -0.431">
            <inertial pos="0.073 0 -0.058" mass="0.9" fullinertia="0.0006 0.0054 0.0058 0 0 0"/>
            <joint name="ankle_l" range="-0.785 0.436" axis="0 -1 0"/>
            <geom name="foot_l_plate" class="visual" size="0.133 0.05 0.01" pos="0.073 0 -0.058" type="box"/>
            <geom name="foot_l_sole" class="sole" size="0.133 0.05 0.01" pos="0.073 0 -0.058" type="box"/>
            <site name="foot_l_origin" class="marker"/>
            <site name="ankle_l_distal_pin" class="marker" pos="-0.059 0.07 -0.0104"/>
            <body name="cuff_foot_l" childclass="cuff" pos="0.07 0 -0.03">
              <inertial pos="0 0 0" mass="0.05" diaginertia="1e-05 1e-05 1e-05"/>
              <joint name="cuff_foot_l_x" axis="1 0 0"/>
              <joint name="cuff_foot_l_z"/>
              <joint name="cuff_foot_l_y" axis="0 1 0"/>
              <geom name="cuff_foot_l_strap" size="0.06 0.012"/>
              <site name="cuff_foot_l_pin"/>
            </body>
          </body>
        </body>
      </body>
      <body name="thigh_r" pos="0 -0.085 0">
        <inertial pos="0 0 -0.2145" mass="2.5" fullinertia="0.0383 0.0383 0.002 0 0 0"/>
        <joint name="hip_r" range="-0.349 1.745" axis="0 -1 0"/>
        <geom name="thigh_r_upright" class="visual" size="0.02 0.0075 0.2145" pos="0 -0.06 -0.2145" type="box"/>
        <site name="thigh_r_origin" class="marker"/>
        <site name="hip_r_distal_pin" class="marker" pos="0.0564 -0.07 -0.0206"/>
        <site name="knee_r_proximal_pin" class="marker" pos="-0.03 -0.07 -0.129"/>
        <body name="knee_r_housing" childclass="sea" pos="-0.03 -0.07 -0.129" quat="0.7071067811865476 0 0.7071067811865475 0">
          <inertial pos="0.10559999999999999 0 0" mass="0.6" diaginertia="0.0002 0.004 0.004"/>
          <joint name="knee_r_pin" class="pin" axis="0 1 0"/>
          <geom name="knee_r_housing_tube" class="housing" size="0.018 0.15839999999999999" pos="0.15839999999999999 0 0" zaxis="1 0 0" type="cylinder"/>
          <body name="knee_r_rotor" pos="0.02 0 0">
            <inertial pos="0 0 0" mass="0.4" diaginertia="1.584410009207057e-05 1.584410009207057e-05 1.584410009207057e-05"/>
            <joint name="knee_r_motor" class="rotor" ref="105.70301412006174" damping="0.0029636446215383803"/>
            <geom name="knee_r_motor_can" class="rotor" size="0.022 0.02" zaxis="1 0 0"/>
          </body>
          <body name="knee_r_nut" pos="0.2919999999999999 0 0">
            <inertial pos="0 0 0" mass="0.5" diaginertia="0.0001 0.0001 0.0001"/>
            <joint name="knee_r_nut" class="nut" range="-0.1 0.1" ref="0.050469471590760706"/>
            <geom name="knee_r_nut_platform" class="nut" size="0.008 0.025 0.025"/>
            <body name="knee_r_end_effector" pos="0.03 0 0">
              <inertial pos="0 0 0" mass="0.27" diaginertia="9.900000000000001e-05 9.900000000000001e-05 9.900000000000001e-05"/>
              <joint name="knee_r_spring" class="spring" stiffness="78900" range="-0.03 0.03"/>
              <geom name="knee_r_ee_rod" class="end_effector" size="0.006 0.015" pos="0.015 0 0" zaxis="1 0 0" type="cylinder"/>
              <site name="knee_r_ee"/>
              <body name="knee_r_rod_eye">
                <inertial pos="0 0 0" mass="0.03" diaginertia="1e-06 1e-06 1e-06"/>
                <joint name="knee_r_pin_axial" class="rod_eye" axis="0 1 0"/>
                <site name="knee_r_rod_end" pos="0.03 0 0"/>
              </body>
            </body>
          </body>
        </body>
        <body name="cuff_thigh_r" childclass="cuff" pos="0 0 -0.2145">
          <inertial pos="0 0 0" mass="0.05" diaginertia="1e-05 1e-05 1e-05"/>
          <joint name="cuff_thigh_r_x" axis="1 0 0"/>
          <joint name="cuff_thigh_r_z"/>
          <joint name="cuff_thigh_r_y" axis="0 1 0"/>
          <geom name="cuff_thigh_r_strap" size="0.06 0.012"/>
          <site name="cuff_thigh_r_pin"/>
        </body>
        <body name="shank_r" pos="0 0 -0.429">
          <inertial pos="0 0 -0.2155" mass="1.8" fullinertia="0.0279 0.0279 0.0015 0 0 0"/>
          <joint name="knee_r" range="0 2.094" axis="0 1 0"/>
          <geom name="shank_r_upright" class="visual" size="0.0175 0.0075 0.2155" pos="0 -0.06 -0.2155" type="box"/>
          <site name="shank_r_origin" class="marker"/>
          <site name="knee_r_distal_pin" class="marker" pos="-0.03 -0.07 -0.052"/>
          <site name="ankle_r_proximal_pin" class="marker" pos="-0.04 -0.07 -0.131"/>
          <body name="ankle_r_housing" childclass="sea" pos="-0.04 -0.07 -0.131" quat="0 -0.685165313167284 0 0.7283875984888661">
            <inertial pos="0.09329428921429221 0 0" mass="0.6" diaginertia="0.0002 0.004 0.004"/>
            <joint name="ankle_r_pin" class="pin" axis="0 1 0"/>
            <geom name="ankle_r_housing_tube" class="housing" size="0.018 0.1399414338214383" pos="0.1399414338214383 0 0" zaxis="1 0 0" type="cylinder"/>
            <body name="ankle_r_rotor" pos="0.02 0 0">
              <inertial pos="0 0 0" mass="0.4" diaginertia="1.584410009207057e-05 1.584410009207057e-05 1.584410009207057e-05"/>
              <joint name="ankle_r_motor" class="rotor" ref="21.61898062662373" damping="0.0029636446215383803"/>
              <geom name="ankle_r_motor_can" class="rotor" size="0.022 0.02" zaxis="1 0 0"/>
            </body>
            <body name="ankle_r_nut" pos="0.2509809640476407 0 0">
              <inertial pos="0 0 0" mass="0.5" diaginertia="0.0001 0.0001 0.0001"/>
              <joint name="ankle_r_nut" class="nut" range="-0.1 0.1" ref="0.010322302894005264"/>
              <geom name="ankle_r_nut_platform" class="nut" size="0.008 0.025 0.025"/>
              <body name="ankle_r_end_effector" pos="0.03 0 0">
                <inertial pos="0 0 0" mass="0.27" diaginertia="9.900000000000001e-05 9.900000000000001e-05 9.900000000000001e-05"/>
                <joint name="ankle_r_spring" class="spring" stiffness="78900" range="-0.03 0.03"/>
                <geom name="ankle_r_ee_rod" class="end_effector" size="0.006 0.015" pos="0.015 0 0" zaxis="1 0 0" type="cylinder"/>
                <site name="ankle_r_ee"/>
                <body name="ankle_r_rod_eye">
                  <inertial pos="0 0 0" mass="0.03" diaginertia="1e-06 1e-06 1e-06"/>
                  <joint name="ankle_r_pin_axial" class="rod_eye" axis="0 1 0"/>
                  <site name="ankle_r_rod_end" pos="0.03 0 0"/>
                </body>
              </body>
            </body>
          </body>
          <body name="cuff_shank_r" childclass="cuff" pos="0 0 -0.2155">
            <inertial pos="0 0 0" mass="0.05" diaginertia="1e-05 1e-05 1e-05"/>
            <joint name="cuff_shank_r_x" axis="1 0 0"/>
            <joint name="cuff_shank_r_z"/>
            <joint name="cuff_shank_r_y" axis="0 1 0"/>
            <geom name="cuff_shank_r_strap" size="0.06 0.012"/>
            <site name="cuff_shank_r_pin"/>
          </body>
          <body name="foot_r" pos="0 0 -0.431">
            <inertial pos="0.073 0 -0.058" mass="0.9" fullinertia="0.0006 0.0054 0.0058 0 0 0"/>
            <joint name="ankle_r" range="-0.785 0.436" axis="0 -1 0"/>
            <geom name="foot_r_plate" class="visual" size="0.133 0.05 0.01" pos="0.073 0 -0.058" type="box"/>
            <geom name="foot_r_sole" class="sole" size="0.133 0.05 0.01" pos="0.073 0 -0.058" type="box"/>
            <site name="foot_r_origin" class="marker"/>
            <site name="ankle_r_distal_pin" class="marker" pos="-0.059 -0.07 -0.0104"/>
            <body name="cuff_foot_r" childclass="cuff" pos="0.07 0 -0.03">
              <inertial pos="0 0 0" mass="0.05" diaginertia="1e-05 1e-05 1e-05"/>
              <joint name="cuff_foot_r_x" axis="1 0 0"/>
              <joint name="cuff_foot_r_z"/>
              <joint name="cuff_foot_r_y" axis="0 1 0"/>
              <geom name="cuff_foot_r_strap" size="0.06 0.012"/>
              <site name="cuff_foot_r_pin"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="hip_l_ee">
      <joint joint="hip_l_nut" coef="1"/>
      <joint joint="hip_l_spring" coef="1"/>
    </fixed>
    <fixed name="knee_l_ee">
      <joint joint="knee_l_nut" coef="1"/>
      <joint joint="knee_l_spring" coef="1"/>
    </fixed>
    <fixed name="ankle_l_ee">
      <joint joint="ankle_l_nut" coef="1"/>
      <joint joint="ankle_l_spring" coef="1"/>
    </fixed>
    <fixed name="hip_r_ee">
      <joint joint="hip_r_nut" coef="1"/>
      <joint joint="hip_r_spring" coef="1"/>
    </fixed>
    <fixed name="knee_r_ee">
      <joint joint="knee_r_nut" coef="1"/>
      <joint joint="knee_r_spring" coef="1"/>
    </fixed>
    <fixed name="ankle_r_ee">
      <joint joint="ankle_r_nut" coef="1"/>
      <joint joint="ankle_r_spring" coef="1"/>
    </fixed>
  </tendon>

  <equality>
    <joint name="hip_l_screw" class="sea" joint1="hip_l_nut" joint2="hip_l_motor" polycoef="0 0.000477464829275686 0 0 0"/>
    <connect name="hip_l_rod_pin" class="sea" site1="hip_l_rod_end" site2="hip_l_distal_pin"/>
    <joint name="knee_l_screw" class="sea" joint1="knee_l_nut" joint2="knee_l_motor" polycoef="0 0.000477464829275686 0 0 0"/>
    <connect name="knee_l_rod_pin" class="sea" site1="knee_l_rod_end" site2="knee_l_distal_pin"/>
    <joint name="ankle_l_screw" class="sea" joint1="ankle_l_nut" joint2="ankle_l_motor" polycoef="0 0.000477464829275686 0 0 0"/>
    <connect name="ankle_l_rod_pin" class="sea" site1="ankle_l_rod_end" site2="ankle_l_distal_pin"/>
    <joint name="hip_r_screw" class="sea" joint1="hip_r_nut" joint2="hip_r_motor" polycoef="0 0.000477464829275686 0 0 0"/>
    <connect name="hip_r_rod_pin" class="sea" site1="hip_r_rod_end" site2="hip_r_distal_pin"/>
    <joint name="knee_r_screw" class="sea" joint1="knee_r_nut" joint2="knee_r_motor" polycoef="0 0.000477464829275686 0 0 0"/>
    <connect name="knee_r_rod_pin" class="sea" site1="knee_r_rod_end" site2="knee_r_distal_pin"/>
    <joint name="ankle_r_screw" class="sea" joint1="ankle_r_nut" joint2="ankle_r_motor" polycoef="0 0.000477464829275686 0 0 0"/>
    <connect name="ankle_r_rod_pin" class="sea" site1="ankle_r_rod_end" site2="ankle_r_distal_pin"/>
    <joint name="lock_hip_l" class="sea" joint1="hip_l" polycoef="0 0 0 0 0" active="false"/>
    <joint name="lock_hip_r" class="sea" joint1="hip_r" polycoef="0 0 0 0 0" active="false"/>
    <joint name="lock_knee_l" class="sea" joint1="knee_l" polycoef="0 0 0 0 0" active="false"/>
    <joint name="lock_knee_r" class="sea" joint1="knee_r" polycoef="0 0 0 0 0" active="false"/>
    <joint name="lock_ankle_l" class="sea" joint1="ankle_l" polycoef="0 0 0 0 0" active="false"/>
    <joint name="lock_ankle_r" class="sea" joint1="ankle_r" polycoef="0 0 0 0 0" active="false"/>
    <connect name="cuff_thigh_l_bind" class="cuff" site1="cuff_thigh_l_pin" site2="human_thigh_l_cuff"/>
    <connect name="cuff_shank_l_bind" class="cuff" site1="cuff_shank_l_pin" site2="human_shank_l_cuff"/>
    <connect name="cuff_foot_l_bind" class="cuff" site1="cuff_foot_l_pin" site2="human_foot_l_cuff"/>
    <connect name="cuff_thigh_r_bind" class="cuff" site1="cuff_thigh_r_pin" site2="human_thigh_r_cuff"/>
    <connect name="cuff_shank_r_bind" class="cuff" site1="cuff_shank_r_pin" site2="human_shank_r_cuff"/>
    <connect name="cuff_foot_r_bind" class="cuff" site1="cuff_foot_r_pin" site2="human_foot_r_cuff"/>
  </equality>

  <actuator>
    <motor name="hip_l_motor" class="motor" joint="hip_l_motor" ctrlrange="-2600 2600" gear="0.000477464829275686"/>
    <motor name="knee_l_motor" class="motor" joint="knee_l_motor" ctrlrange="-2600 2600" gear="0.000477464829275686"/>
    <motor name="ankle_l_motor" class="motor" joint="ankle_l_motor" ctrlrange="-2600 2600" gear="0.000477464829275686"/>
    <motor name="hip_r_motor" class="motor" joint="hip_r_motor" ctrlrange="-2600 2600" gear="0.000477464829275686"/>
    <motor name="knee_r_motor" class="motor" joint="knee_r_motor" ctrlrange="-2600 2600" gear="0.000477464829275686"/>
    <motor name="ankle_r_motor" class="motor" joint="ankle_r_motor" ctrlrange="-2600 2600" gear="0.000477464829275686"/>
    <motor name="hip_l_disturbance" joint="hip_l_nut"/>
    <motor name="knee_l_disturbance" joint="knee_l_nut"/>
    <motor name="ankle_l_disturbance" joint="ankle_l_nut"/>
    <motor name="hip_r_disturbance" joint="hip_r_nut"/>
    <motor name="knee_r_disturbance" joint="knee_r_nut"/>
    <motor name="ankle_r_disturbance" joint="ankle_r_nut"/>
    <position name="human_hip_l" class="human" joint="human_hip_l"/>
    <position name="human_knee_l" class="human" joint="human_knee_l"/>
    <position name="human_ankle_l" class="human" joint="human_ankle_l"/>
    <position name="human_hip_r" class="human" joint="human_hip_r"/>
    <position name="human_knee_r" class="human" joint="human_knee_r"/>
    <position name="human_ankle_r" class="human" joint="human_ankle_r"/>
  </actuator>

  <sensor>
    <jointpos joint="hip_l_spring" name="hip_l_spring_pos"/>
    <jointvel joint="hip_l_spring" name="hip_l_spring_vel"/>
    <jointpos joint="hip_l_nut" name="hip_l_nut_pos"/>
    <jointvel joint="hip_l_nut" name="hip_l_nut_vel"/>
    <jointpos joint="hip_l_motor" name="hip_l_motor_pos"/>
    <jointvel joint="hip_l_motor" name="hip_l_motor_vel"/>

    <tendonpos tendon="hip_l_ee" name="hip_l_ee_pos"/>

    <tendonvel tendon="hip_l_ee" name="hip_l_ee_vel"/>
    <jointpos joint="hip_l" name="hip_l_joint_pos"/>
    <jointvel joint="hip_l" name="hip_l_joint_vel"/>
    <force site="hip_l_ee" name="hip_l_ee_force"/>

    <actuatorfrc actuator="hip_l_motor" name="hip_l_motor_force"/>
    <jointpos joint="knee_l_spring" name="knee_l_spring_pos"/>
    <jointvel joint="knee_l_spring" name="knee_l_spring_vel"/>
    <jointpos joint="knee_l_nut" name="knee_l_nut_pos"/>
    <jointvel joint="knee_l_nut" name="knee_l_nut_vel"/>
    <jointpos joint="knee_l_motor" name="knee_l_motor_pos"/>
    <jointvel joint="knee_l_motor" name="knee_l_motor_vel"/>

    <tendonpos tendon="knee_l_ee" name="knee_l_ee_pos"/>

    <tendonvel tendon="knee_l_ee" name="knee_l_ee_vel"/>
    <jointpos joint="knee_l" name="knee_l_joint_pos"/>
    <jointvel joint="knee_l" name="knee_l_joint_vel"/>
    <force site="knee_l_ee" name="knee_l_ee_force"/>

    <actuatorfrc actuator="knee_l_motor" name="knee_l_motor_force"/>
    <jointpos joint="ankle_l_spring" name="ankle_l_spring_pos"/>
    <jointvel joint="ankle_l_spring" name="ankle_l_spring_vel"/>
    <jointpos joint="ankle_l_nut" name="ankle_l_nut_pos"/>
    <jointvel joint="ankle_l_nut" name="ankle_l_nut_vel"/>
    <jointpos joint="ankle_l_motor" name="ankle_l_motor_pos"/>
    <jointvel joint="ankle_l_motor" name="ankle_l_motor_vel"/>

    <tendonpos tendon="ankle_l_ee" name="ankle_l_ee_pos"/>

    <tendonvel tendon="ankle_l_ee" name="ankle_l_ee_vel"/>
    <jointpos joint="ankle_l" name="ankle_l_joint_pos"/>
    <jointvel joint="ankle_l" name="ankle_l_joint_vel"/>
    <force site="ankle_l_ee" name="ankle_l_ee_force"/>

    <actuatorfrc actuator="ankle_l_motor" name="ankle_l_motor_force"/>
    <jointpos joint="hip_r_spring" name="hip_r_spring_pos"/>
    <jointvel joint="hip_r_spring" name="hip_r_spring_vel"/>
    <jointpos joint="hip_r_nut" name="hip_r_nut_pos"/>
    <jointvel joint="hip_r_nut" name="hip_r_nut_vel"/>
    <jointpos joint="hip_r_motor" name="hip_r_motor_pos"/>
    <jointvel joint="hip_r_motor" name="hip_r_motor_vel"/>

    <tendonpos tendon="hip_r_ee" name="hip_r_ee_pos"/>

    <tendonvel tendon="hip_r_ee" name="hip_r_ee_vel"/>
    <jointpos joint="hip_r" name="hip_r_joint_pos"/>
    <jointvel joint="hip_r" name="hip_r_joint_vel"/>
    <force site="hip_r_ee" name="hip_r_ee_force"/>

    <actuatorfrc actuator="hip_r_motor" name="hip_r_motor_force"/>
    <jointpos joint="knee_r_spring" name="knee_r_spring_pos"/>
    <jointvel joint="knee_r_spring" name="knee_r_spring_vel"/>
    <jointpos joint="knee_r_nut" name="knee_r_nut_pos"/>
    <jointvel joint="knee_r_nut" name="knee_r_nut_vel"/>
    <jointpos joint="knee_r_motor" name="knee_r_motor_pos"/>
    <jointvel joint="knee_r_motor" name="knee_r_motor_vel"/>

    <tendonpos tendon="knee_r_ee" name="knee_r_ee_pos"/>

    <tendonvel tendon="knee_r_ee" name="knee_r_ee_vel"/>
    <jointpos joint="knee_r" name="knee_r_joint_pos"/>
    <jointvel joint="knee_r" name="knee_r_joint_vel"/>
    <force site="knee_r_ee" name="knee_r_ee_force"/>

    <actuatorfrc actuator="knee_r_motor" name="knee_r_motor_force"/>
    <jointpos joint="ankle_r_spring" name="ankle_r_spring_pos"/>
    <jointvel joint="ankle_r_spring" name="ankle_r_spring_vel"/>
    <jointpos joint="ankle_r_nut" name="ankle_r_nut_pos"/>
    <jointvel joint="ankle_r_nut" name="ankle_r_nut_vel"/>
    <jointpos joint="ankle_r_motor" name="ankle_r_motor_pos"/>
    <jointvel joint="ankle_r_motor" name="ankle_r_motor_vel"/>

    <tendonpos tendon="ankle_r_ee" name="ankle_r_ee_pos"/>

    <tendonvel tendon="ankle_r_ee" name="ankle_r_ee_vel"/>
    <jointpos joint="ankle_r" name="ankle_r_joint_pos"/>
    <jointvel joint="ankle_r" name="ankle_r_joint_vel"/>
    <force site="ankle_r_ee" name="ankle_r_ee_force"/>

    <actuatorfrc actuator="ankle_r_motor" name="ankle_r_motor_force"/>
    <jointpos joint="cuff_thigh_l_x" name="cuff_thigh_l_x_pos"/>
    <jointvel joint="cuff_thigh_l_x" name="cuff_thigh_l_x_vel"/>
    <jointpos joint="cuff_thigh_l_z" name="cuff_thigh_l_z_pos"/>
    <jointvel joint="cuff_thigh_l_z" name="cuff_thigh_l_z_vel"/>
    <jointpos joint="cuff_shank_l_x" name="cuff_shank_l_x_pos"/>
    <jointvel joint="cuff_shank_l_x" name="cuff_shank_l_x_vel"/>
    <jointpos joint="cuff_shank_l_z" name="cuff_shank_l_z_pos"/>
    <jointvel joint="cuff_shank_l_z" name="cuff_shank_l_z_vel"/>
    <jointpos joint="cuff_foot_l_x" name="cuff_foot_l_x_pos"/>
    <jointvel joint="cuff_foot_l_x" name="cuff_foot_l_x_vel"/>
    <jointpos joint="cuff_foot_l_z" name="cuff_foot_l_z_pos"/>
    <jointvel joint="cuff_foot_l_z" name="cuff_foot_l_z_vel"/>
    <jointpos joint="cuff_thigh_r_x" name="cuff_thigh_r_x_pos"/>
    <jointvel joint="cuff_thigh_r_x" name="cuff_thigh_r_x_vel"/>
    <jointpos joint="cuff_thigh_r_z" name="cuff_thigh_r_z_pos"/>
    <jointvel joint="cuff_thigh_r_z" name="cuff_thigh_r_z_vel"/>
    <jointpos joint="cuff_shank_r_x" name="cuff_shank_r_x_pos"/>
    <jointvel joint="cuff_shank_r_x" name="cuff_shank_r_x_vel"/>
    <jointpos joint="cuff_shank_r_z" name="cuff_shank_r_z_pos"/>
    <jointvel joint="cuff_shank_r_z" name="cuff_shank_r_z_vel"/>
    <jointpos joint="cuff_foot_r_x" name="cuff_foot_r_x_pos"/>
    <jointvel joint="cuff_foot_r_x" name="cuff_foot_r_x_vel"/>
    <jointpos joint="cuff_foot_r_z" name="cuff_foot_r_z_pos"/>
    <jointvel joint="cuff_foot_r_z" name="cuff_foot_r_z_vel"/>
    <jointpos joint="human_hip_l" name="human_hip_l_pos"/>
    <jointpos joint="human_knee_l" name="human_knee_l_pos"/>
    <jointpos joint="human_ankle_l" name="human_ankle_l_pos"/>
    <jointpos joint="human_hip_r" name="human_hip_r_pos"/>
    <jointpos joint="human_knee_r" name="human_knee_r_pos"/>
    <jointpos joint="human_ankle_r" name="human_ankle_r_pos"/>
  </sensor>
</mujoco>
