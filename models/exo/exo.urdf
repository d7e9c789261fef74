<?xml version="1.0"?>
<!-- seasim lower-limb exoskeleton: pelvis frame and, per leg, thigh, shank and foot links with
     hip, knee and ankle flexion in the sagittal plane. Hand-written for seasim (not a vendor file).
     Frames: x forward, y left, z up; every joint turns about the lateral axis, signed so that a
     positive angle is flexion (hip, knee) or dorsiflexion (ankle).
     Link lengths are those of the default adult (1.75 m, Winter 2009 table 4.1 / fig. 4.1):
     thigh 0.245 H = 0.429 m, shank 0.246 H = 0.431 m, ankle height 0.039 H = 0.068 m,
     foot length 0.152 H = 0.266 m. Exo link masses are seasim design assumptions of an
     aluminium frame (models/exo/README.md, step 2). The SEAs are added by seasim's builder from
     the mount specification; they are not part of this file. -->
<robot name="seasim_exo">
  <link name="pelvis">
    <!-- Hip frame with the two hip bearings and the harness: 6 kg, a 0.30 x 0.30 x 0.12 m box. -->
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="6.0"/>
      <inertia ixx="0.052" ixy="0" ixz="0" iyy="0.052" iyz="0" izz="0.09"/>
    </inertial>
    <visual name="pelvis_frame">
      <origin xyz="0 0 0.05"/>
      <geometry><box size="0.12 0.30 0.06"/></geometry>
    </visual>
  </link>

  <!-- ============================ left leg ============================ -->
  <link name="thigh_l">
    <!-- 2.5 kg upright, COM at mid-length; inertia of a 0.429 m rod about its centre, m L^2 / 12. -->
    <inertial>
      <origin xyz="0 0 -0.2145"/>
      <mass value="2.5"/>
      <inertia ixx="0.0383" ixy="0" ixz="0" iyy="0.0383" iyz="0" izz="0.002"/>
    </inertial>
    <visual name="thigh_l_upright">
      <origin xyz="0 0.06 -0.2145"/>
      <geometry><box size="0.04 0.015 0.429"/></geometry>
    </visual>
  </link>
  <link name="shank_l">
    <inertial>
      <origin xyz="0 0 -0.2155"/>
      <mass value="1.8"/>
      <inertia ixx="0.0279" ixy="0" ixz="0" iyy="0.0279" iyz="0" izz="0.0015"/>
    </inertial>
    <visual name="shank_l_upright">
      <origin xyz="0 0.06 -0.2155"/>
      <geometry><box size="0.035 0.015 0.431"/></geometry>
    </visual>
  </link>
  <link name="foot_l">
    <!-- Foot plate, 0.9 kg: 0.266 m long, heel 0.06 m behind the ankle, sole 0.068 m below it. -->
    <inertial>
      <origin xyz="0.073 0 -0.058"/>
      <mass value="0.9"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0054" iyz="0" izz="0.0058"/>
    </inertial>
    <visual name="foot_l_plate">
      <origin xyz="0.073 0 -0.058"/>
      <geometry><box size="0.266 0.10 0.02"/></geometry>
    </visual>
    <collision name="foot_l_sole">
      <origin xyz="0.073 0 -0.058"/>
      <geometry><box size="0.266 0.10 0.02"/></geometry>
    </collision>
  </link>
  <joint name="hip_l" type="revolute">
    <!-- Hip 0.085 m left of the pelvis centre (hip joint centres ~0.17 m apart). Axis -y: a
         positive angle swings the thigh forward (flexion). Range -20 deg (extension) to 100 deg. -->
    <parent link="pelvis"/>
    <child link="thigh_l"/>
    <origin xyz="0 0.085 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.349" upper="1.745" effort="150" velocity="8"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <!-- Axis +y: positive flexion moves the shank backward. Range 0 to 120 deg. -->
    <parent link="thigh_l"/>
    <child link="shank_l"/>
    <origin xyz="0 0 -0.429"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.094" effort="150" velocity="10"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <!-- Axis -y: positive dorsiflexion lifts the toes. Range -45 deg (plantarflexion) to 25 deg. -->
    <parent link="shank_l"/>
    <child link="foot_l"/>
    <origin xyz="0 0 -0.431"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.785" upper="0.436" effort="150" velocity="8"/>
  </joint>

  <!-- ============================ right leg =========================== -->
  <link name="thigh_r">
    <inertial>
      <origin xyz="0 0 -0.2145"/>
      <mass value="2.5"/>
      <inertia ixx="0.0383" ixy="0" ixz="0" iyy="0.0383" iyz="0" izz="0.002"/>
    </inertial>
    <visual name="thigh_r_upright">
      <origin xyz="0 -0.06 -0.2145"/>
      <geometry><box size="0.04 0.015 0.429"/></geometry>
    </visual>
  </link>
  <link name="shank_r">
    <inertial>
      <origin xyz="0 0 -0.2155"/>
      <mass value="1.8"/>
      <inertia ixx="0.0279" ixy="0" ixz="0" iyy="0.0279" iyz="0" izz="0.0015"/>
    </inertial>
    <visual name="shank_r_upright">
      <origin xyz="0 -0.06 -0.2155"/>
      <geometry><box size="0.035 0.015 0.431"/></geometry>
    </visual>
  </link>
  <link name="foot_r">
    <inertial>
      <origin xyz="0.073 0 -0.058"/>
      <mass value="0.9"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0054" iyz="0" izz="0.0058"/>
    </inertial>
    <visual name="foot_r_plate">
      <origin xyz="0.073 0 -0.058"/>
      <geometry><box size="0.266 0.10 0.02"/></geometry>
    </visual>
    <collision name="foot_r_sole">
      <origin xyz="0.073 0 -0.058"/>
      <geometry><box size="0.266 0.10 0.02"/></geometry>
    </collision>
  </link>
  <joint name="hip_r" type="revolute">
    <parent link="pelvis"/>
    <child link="thigh_r"/>
    <origin xyz="0 -0.085 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.349" upper="1.745" effort="150" velocity="8"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/>
    <child link="shank_r"/>
    <origin xyz="0 0 -0.429"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.094" effort="150" velocity="10"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shank_r"/>
    <child link="foot_r"/>
    <origin xyz="0 0 -0.431"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.785" upper="0.436" effort="150" velocity="8"/>
  </joint>
</robot>
