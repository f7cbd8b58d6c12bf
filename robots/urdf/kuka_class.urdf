<?xml version="1.0"?>
<!-- KUKA-class 6-axis arm written for the weldtrack tests (a KR 16-sized geometry in
     ROS-Industrial frame style; masses and inertias are our estimates). -->
<robot name="kuka_class">
  <link name="world"/>
  <joint name="world-base_link" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial>
      <mass value="120"/>
      <origin xyz="-0.1 0 0.15" rpy="0 0 0"/>
      <inertia ixx="4" iyy="5" izz="6" ixy="0" ixz="0.1" iyz="0"/>
    </inertial>
  </link>
  <joint name="joint_a1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.675" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.22" upper="3.22" effort="600" velocity="2.72"/>
    <dynamics damping="2.0" friction="5.0"/>
  </joint>
  <link name="link_1">
    <inertial>
      <mass value="60"/>
      <origin xyz="0.08 0.02 -0.15" rpy="0 0 0"/>
      <inertia ixx="2.1" iyy="2.5" izz="1.8" ixy="0.05" ixz="-0.1" iyz="0.02"/>
    </inertial>
  </link>
  <joint name="joint_a2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.26 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.7" upper="0.61" effort="600" velocity="2.72"/>
    <dynamics damping="2.0" friction="5.0"/>
  </joint>
  <link name="link_2">
    <inertial>
      <mass value="35"/>
      <origin xyz="0.34 0 0.02" rpy="0 0 0"/>
      <inertia ixx="0.35" iyy="2.9" izz="2.8" ixy="0" ixz="0.02" iyz="0"/>
    </inertial>
  </link>
  <joint name="joint_a3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.68 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.26" upper="2.68" effort="300" velocity="2.72"/>
    <dynamics damping="1.0" friction="3.0"/>
  </joint>
  <link name="link_3">
    <inertial>
      <mass value="25"/>
      <origin xyz="0.12 0 -0.03" rpy="0 0 0"/>
      <inertia ixx="0.3" iyy="0.8" izz="0.7" ixy="0.01" ixz="0.03" iyz="0"/>
    </inertial>
  </link>
  <joint name="cable_box_joint" type="fixed">
    <parent link="link_3"/>
    <child link="cable_box"/>
    <origin xyz="0.05 0.12 0.06" rpy="0.3 0 0.7853981633974483"/>
  </joint>
  <link name="cable_box">
    <inertial>
      <mass value="2.5"/>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <inertia ixx="0.004" iyy="0.006" izz="0.007" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="joint_a4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.67 0 -0.035" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.1" upper="6.1" effort="120" velocity="5.96"/>
    <dynamics damping="0.5" friction="1.5"/>
  </joint>
  <link name="link_4">
    <inertial>
      <mass value="12"/>
      <origin xyz="-0.2 0 0" rpy="0 0 0"/>
      <inertia ixx="0.05" iyy="0.25" izz="0.25" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="joint_a5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.26" upper="2.26" effort="120" velocity="5.96"/>
    <dynamics damping="0.5" friction="1.5"/>
  </joint>
  <link name="link_5">
    <inertial>
      <mass value="4"/>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <inertia ixx="0.01" iyy="0.012" izz="0.012" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="joint_a6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.158 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.1" upper="6.1" effort="60" velocity="8.4"/>
    <dynamics damping="0.2" friction="0.5"/>
  </joint>
  <link name="link_6">
    <inertial>
      <mass value="0.6"/>
      <origin xyz="-0.01 0 0" rpy="0 0 0"/>
      <inertia ixx="0.0008" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="link_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="tool0"/>
  <joint name="finger_joint" type="prismatic">
    <parent link="link_6"/>
    <child link="finger"/>
    <origin xyz="0.02 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.02" effort="20" velocity="0.1"/>
  </joint>
  <link name="finger">
    <inertial>
      <mass value="0.2"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
