<?xml version="1.0"?>
<!-- Franka Emika Panda with the Franka Hand, authored by fragaria from
     shared/facts/franka-panda.md (written by scenes/robots/make_panda_urdf.py).
     Joint origins reproduce the modified-DH table; position limits are the
     wider ones the paper's simulation used; capsules are pybullet-style
     <capsule radius length> (length between the cap centres, along z). -->
<robot name="panda">
  <link name="panda_link0">
    <inertial>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <mass value="2.8"/>
      <inertia ixx="0.00534333" ixy="0" ixz="0" iyy="0.00534333" iyz="0" izz="0.00504"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="87.0" velocity="2.175"/>
  </joint>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="4.971"/>
      <inertia ixx="0.0245236" ixy="0" ixz="0" iyy="0.0245236" iyz="0" izz="0.0089478"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.8326" upper="1.8326" effort="87.0" velocity="2.175"/>
  </joint>
  <link name="panda_link2">
    <inertial>
      <origin xyz="0 -0.03888888889 0" rpy="0 0 0"/>
      <mass value="0.647"/>
      <inertia ixx="0.00317669" ixy="5.35568e-20" ixz="-3.27941e-36" iyy="0.00151925" iyz="5.35568e-20" izz="0.00282204"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.07 0" rpy="0 1.570796327 -1.570796327"/>
      <geometry><capsule radius="0.06" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="87.0" velocity="2.175"/>
  </joint>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <mass value="3.229"/>
      <inertia ixx="0.01262" ixy="0" ixz="0" iyy="0.01262" iyz="0" izz="0.0058122"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.13"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="0.0" effort="87.0" velocity="2.175"/>
  </joint>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.01865063863 0 0" rpy="0 0 0"/>
      <mass value="3.588"/>
      <inertia ixx="0.00743354" ixy="1.62765e-19" ixz="8.13824e-20" iyy="0.0102749" iyz="-9.96647e-36" izz="0.00883339"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.04125 0 0" rpy="0 1.570796327 3.141592654"/>
      <geometry><capsule radius="0.055" length="0.0825"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="12.0" velocity="2.61"/>
  </joint>
  <link name="panda_link5">
    <inertial>
      <origin xyz="0 0 -0.23" rpy="0 0 0"/>
      <mass value="1.226"/>
      <inertia ixx="0.00656932" ixy="0" ixz="0" iyy="0.00656932" iyz="0" izz="0.00185433"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.23" rpy="0 0 0"/>
      <geometry><capsule radius="0.055" length="0.18"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0873" upper="3.8223" effort="12.0" velocity="2.61"/>
  </joint>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.02353488372 0 0" rpy="0 0 0"/>
      <mass value="1.667"/>
      <inertia ixx="0.00252958" ixy="0" ixz="-5.25232e-20" iyy="0.00419024" iyz="0" izz="0.00374442"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><capsule radius="0.05" length="0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.044 0 0" rpy="0 1.570796327 0"/>
      <geometry><capsule radius="0.05" length="0.088"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="12.0" velocity="2.61"/>
  </joint>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.736"/>
      <inertia ixx="0.000815733" ixy="0" ixz="0" iyy="0.000815733" iyz="0" izz="0.0007452"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><capsule radius="0.045" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0.107" rpy="0 0 -0.785398163"/>
  </joint>
  <link name="panda_hand">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.00265233" ixy="0" ixz="0" iyy="0.000438" iyz="0" izz="0.00265233"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 1.570796327 1.570796327"/>
      <geometry><capsule radius="0.03" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="panda_leftfinger">
    <inertial>
      <origin xyz="0 0.007 -0.01" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="6.305e-06" ixy="0" ixz="0" iyy="6.625e-06" iyz="0" izz="6.8e-07"/>
    </inertial>
    <collision>
      <origin xyz="-0.004 0.007 -0.01" rpy="0 0 0"/>
      <geometry><capsule radius="0.006" length="0.058"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.004 0.007 -0.01" rpy="0 0 0"/>
      <geometry><capsule radius="0.006" length="0.058"/></geometry>
    </collision>
  </link>
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20.0" velocity="0.1"/>
  </joint>
  <link name="panda_rightfinger">
    <inertial>
      <origin xyz="0 -0.007 -0.01" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="6.305e-06" ixy="0" ixz="0" iyy="6.625e-06" iyz="0" izz="6.8e-07"/>
    </inertial>
    <collision>
      <origin xyz="-0.004 -0.007 -0.01" rpy="0 0 0"/>
      <geometry><capsule radius="0.006" length="0.058"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.004 -0.007 -0.01" rpy="0 0 0"/>
      <geometry><capsule radius="0.006" length="0.058"/></geometry>
    </collision>
  </link>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20.0" velocity="0.1"/>
  </joint>
  <joint name="panda_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
  <link name="panda_tcp"/>
</robot>
