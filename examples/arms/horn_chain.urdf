<?xml version="1.0"?>
<!-- Horn's three-link chain (MIT AI Memo 478) with a 2 kg payload: the same model as
     kinematica.spatial.horn_chain(); SI units.  Column: solid cylinder 10 kg, R 0.1 m, H 0.5 m;
     upper arm: thin rod 4 kg, 0.5 m, plus 1 kg at its end; forearm: thin rod 3 kg, 0.4 m, plus
     the 2 kg payload at its end (combined inertias below). -->
<robot name="horn_chain">
  <link name="base"/>
  <link name="column">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.233333333333333" iyy="0.233333333333333" izz="0.05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="upper_arm">
    <!-- rod along +z from the shoulder (theta2 from the vertical), 1 kg at its end: com 0.3 m; forearm com 0.28 m -->
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.133333333333333" iyy="0.133333333333333" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0 0 0.28" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.088" iyy="0.088" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="tool"/>
  <joint name="waist" type="continuous">
    <parent link="base"/><child link="column"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="column"/><child link="upper_arm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="100" velocity="5"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="100" velocity="5"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="forearm"/><child link="tool"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
  </joint>
</robot>
