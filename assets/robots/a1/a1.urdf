<?xml version="1.0" encoding="utf-8"?>
<!-- Galaxea A1 arm for the DA-MMP workbench.
     Joint origins, axes, position/velocity/effort limits, masses and inertias are the figures
     of the public A1 description A1_URDF_0607_0028. Its meshes are not used: every link has
     simple primitives (cylinders, boxes) sized from the joint offsets, identical for visual
     and collision, so this file is plain URDF that loads in any tool.
     Changes from the reference:
     - gripper1_axis / gripper2_axis are prismatic (0..0.03 m, 0.25 m/s); the axis is flipped
       to "0 0 -1" so that increasing the joint value opens the finger (0 = pinching a ring
       rim of 10 mm thickness between the finger pads).
     - a fixed link "tcp" sits on arm_seg6's z axis between the finger pads (0.05 m out):
       z_tcp is the approach direction, y_tcp the fingers' travel axis, x_tcp the release
       direction of a held ring.
     Acceleration limits are not part of URDF; they live in assets/config/scene.toml. -->
<robot name="galaxea_a1">
  <material name="grey"><color rgba="0.79216 0.81961 0.93333 1"/></material>
  <material name="white"><color rgba="1 1 1 1"/></material>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.00056269 -4.1498E-06 0.038934" rpy="0 0 0" />
      <mass value="1.0" />
      <inertia ixx="0.0010597" ixy="1.6825E-07" ixz="1.9821E-05" iyy="0.0010647" iyz="1.9312E-07" izz="0.0011787" />
    </inertial>
    <visual><origin xyz="0 0 0.0446" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.0892"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.0446" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.0892"/></geometry></collision>
  </link>
  <link name="arm_seg1">
    <inertial>
      <origin xyz="-1.4403E-06 -0.00074041 0.056573" rpy="0 0 0" />
      <mass value="1.391" />
      <inertia ixx="0.00058101" ixy="-7.5672E-09" ixz="-2.9207E-08" iyy="0.00070857" iyz="8.5639E-07" izz="0.00044583" />
    </inertial>
    <visual><origin xyz="0 0 0.03075" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.0615"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.03075" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.0615"/></geometry></collision>
  </link>
  <link name="arm_seg2">
    <inertial>
      <origin xyz="0.23622 0.016356 9.154E-05" rpy="0 0 0" />
      <mass value="1.3" />
      <inertia ixx="0.00060643" ixy="-0.00041827" ixz="0.00014951" iyy="0.0075939" iyz="8.093E-06" izz="0.0075715" />
    </inertial>
    <visual><origin xyz="0.17464 0.01 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.04" length="0.34928"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.17464 0.01 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.04" length="0.34928"/></geometry></collision>
  </link>
  <link name="arm_seg3">
    <inertial>
      <origin xyz="0.054443 0.045347 0.00042807" rpy="0 0 0" />
      <mass value="0.818" />
      <inertia ixx="0.0013904" ixy="-0.00022559" ixz="9.6874E-06" iyy="0.00059564" iyz="7.1658E-06" izz="0.0014962" />
    </inertial>
    <visual><origin xyz="0.035 -0.002 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.04" length="0.07"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.035 -0.002 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.04" length="0.07"/></geometry></collision>
  </link>
  <link name="arm_seg4">
    <inertial>
      <origin xyz="7.6256E-07 -0.0021448 0.27415" rpy="0 0 0" />
      <mass value="0.816" />
      <inertia ixx="9.7042E-05" ixy="-5.177E-09" ixz="-2.2681E-09" iyy="0.00010174" iyz="8.2528E-07" izz="8.4501E-05" />
    </inertial>
    <visual><origin xyz="0 0 0.1638" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.2276"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.1638" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.2276"/></geometry></collision>
  </link>
  <link name="arm_seg5">
    <inertial>
      <origin xyz="-3.9997E-06 -0.05431 0.0034482" rpy="0 0 0" />
      <mass value="0.801" />
      <inertia ixx="0.00011332" ixy="7.432E-08" ixz="1.368E-08" iyy="8.3999E-05" iyz="-1.6234E-05" izz="9.8497E-05" />
    </inertial>
    <visual><origin xyz="0 -0.045 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.035" length="0.09"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 -0.045 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.035" length="0.09"/></geometry></collision>
  </link>
  <link name="arm_seg6">
    <inertial>
      <origin xyz="2.406E-06 -9.4582E-08 -0.038796" rpy="0 0 0" />
      <mass value="0.465" />
      <inertia ixx="0.00011445" ixy="3.336E-10" ixz="1.4799E-08" iyy="0.00011239" iyz="-6.1057E-10" izz="7.4519E-05" />
    </inertial>
    <visual><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.06"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.06"/></geometry></collision>
  </link>
  <link name="gripper1">
    <inertial>
      <origin xyz="0.022575 -0.01276 0.015787" rpy="0 0 0" />
      <mass value="0.057" />
      <inertia ixx="1.7676E-06" ixy="8.2594E-08" ixz="2.5995E-07" iyy="4.7258E-06" iyz="1.2291E-07" izz="5.2672E-06" />
    </inertial>
    <visual><origin xyz="0.0325 -0.014 0.003914" rpy="0 0 0"/><geometry><box size="0.065 0.02 0.006"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.0325 -0.014 0.003914" rpy="0 0 0"/><geometry><box size="0.065 0.02 0.006"/></geometry></collision>
  </link>
  <link name="gripper2">
    <inertial>
      <origin xyz="0.022575 -0.01276 0.015787" rpy="0 0 0" />
      <mass value="0.057" />
      <inertia ixx="1.7676E-06" ixy="8.2594E-08" ixz="2.5995E-07" iyy="4.7258E-06" iyz="1.2291E-07" izz="5.2672E-06" />
    </inertial>
    <visual><origin xyz="0.0325 -0.014 0.003914" rpy="0 0 0"/><geometry><box size="0.065 0.02 0.006"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.0325 -0.014 0.003914" rpy="0 0 0"/><geometry><box size="0.065 0.02 0.006"/></geometry></collision>
  </link>
  <link name="tcp"/>
  <joint name="arm_joint1" type="revolute">
    <origin xyz="-0.0011147 0 0.0892" rpy="0 0 3.1416" />
    <parent link="base_link" />
    <child link="arm_seg1" />
    <axis xyz="0 0 1" />
    <limit lower="-2.8798" upper="2.8798" effort="40" velocity="20.944" />
  </joint>
  <joint name="arm_joint2" type="revolute">
    <origin xyz="0 -4E-05 0.0615" rpy="1.5708 0 0" />
    <parent link="arm_seg1" />
    <child link="arm_seg2" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="3.1415" effort="40" velocity="20.944" />
  </joint>
  <joint name="arm_joint3" type="revolute">
    <origin xyz="0.34928 0.02 0" rpy="0 0 1.5708" />
    <parent link="arm_seg2" />
    <child link="arm_seg3" />
    <axis xyz="0 0 1" />
    <limit lower="-3.3161" upper="0" effort="27" velocity="7.5398" />
  </joint>
  <joint name="arm_joint4" type="revolute">
    <origin xyz="0.07 -0.00395 -4E-05" rpy="-1.5708 1.5708 0" />
    <parent link="arm_seg3" />
    <child link="arm_seg4" />
    <axis xyz="0 0 1" />
    <limit lower="-2.8798" upper="2.8798" effort="7" velocity="25.133" />
  </joint>
  <joint name="arm_joint5" type="revolute">
    <origin xyz="0 0 0.2776" rpy="-1.5708 0 3.1416" />
    <parent link="arm_seg4" />
    <child link="arm_seg5" />
    <axis xyz="0 0 1" />
    <limit lower="-1.6581" upper="1.6581" effort="7" velocity="25.133" />
  </joint>
  <joint name="arm_joint6" type="revolute">
    <origin xyz="0 -0.1575 -0.00023266" rpy="1.5708 0 0" />
    <parent link="arm_seg5" />
    <child link="arm_seg6" />
    <axis xyz="0 0 1" />
    <limit lower="-2.8798" upper="2.8798" effort="7" velocity="25.133" />
  </joint>
  <joint name="gripper1_axis" type="prismatic">
    <origin xyz="0.014 -0.011914 0.003125" rpy="1.5708 -1.5708 3.1415" />
    <parent link="arm_seg6" />
    <child link="gripper1" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="0.03" effort="200" velocity="0.25" />
  </joint>
  <joint name="gripper2_axis" type="prismatic">
    <origin xyz="-0.014 0.011914 0.003125" rpy="-1.5708 -1.5708 3.1415" />
    <parent link="arm_seg6" />
    <child link="gripper2" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="0.03" effort="200" velocity="0.25" />
  </joint>
  <joint name="tcp_joint" type="fixed">
    <origin xyz="0 0 0.05" rpy="0 0 0" />
    <parent link="arm_seg6" />
    <child link="tcp" />
  </joint>
</robot>
