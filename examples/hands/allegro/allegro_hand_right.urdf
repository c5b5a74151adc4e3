<?xml version="1.0"?>
<!-- The Allegro hand (right), kinematics from its maker's published numbers: joint names,
     origins, axes and limits as in simlabrobotics/allegro_hand_ros; collision shapes are the
     boxes and fingertip spheres given there (no meshes), except the distal links' boxes
     (link_3.0, 7.0, 11.0, 15.0): the published ones run on to the tip sphere's centre, 11 mm
     past the maker's meshes link_3.0.STL and link_15.0.STL (their z ends at 0.0157 and
     0.0313), where the narrower fingertip (link_*_tip, the sphere) is the finger; here they
     end where the meshes do. Lengths in metres, angles in radians.
     Masses: 0.4 kg palm, links 0.03-0.05 kg (simple boxes; the published file gives none). -->
<robot name="allegro_hand_right">
  <link name="base_link">
    <inertial><origin xyz="-0.0093 0 -0.0475"/><mass value="0.4"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="-0.0093 0 -0.0475" rpy="0 0 0"/><geometry><box size="0.0408 0.113 0.095"/></geometry></collision>
  </link>
  <link name="link_0.0">
    <inertial><origin xyz="0 0 0.0082"/><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.0082" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0164"/></geometry></collision>
  </link>
  <joint name="joint_0.0" type="revolute">
    <parent link="base_link"/><child link="link_0.0"/>
    <origin xyz="0 0.0435 -0.001542" rpy="-0.08726646255 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_1.0">
    <inertial><origin xyz="0 0 0.027"/><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.027" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.054"/></geometry></collision>
  </link>
  <joint name="joint_1.0" type="revolute">
    <parent link="link_0.0"/><child link="link_1.0"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_2.0">
    <inertial><origin xyz="0 0 0.0192"/><mass value="0.04"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.0192" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0384"/></geometry></collision>
  </link>
  <joint name="joint_2.0" type="revolute">
    <parent link="link_1.0"/><child link="link_2.0"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_3.0">
    <inertial><origin xyz="0 0 0.01335"/><mass value="0.03"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.00785" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0157"/></geometry></collision>
  </link>
  <joint name="joint_3.0" type="revolute">
    <parent link="link_2.0"/><child link="link_3.0"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_3.0_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="joint_3.0_tip" type="fixed">
    <parent link="link_3.0"/><child link="link_3.0_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <link name="link_4.0">
    <inertial><origin xyz="0 0 0.0082"/><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.0082" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0164"/></geometry></collision>
  </link>
  <joint name="joint_4.0" type="revolute">
    <parent link="base_link"/><child link="link_4.0"/>
    <origin xyz="0 0 0.0007" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_5.0">
    <inertial><origin xyz="0 0 0.027"/><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.027" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.054"/></geometry></collision>
  </link>
  <joint name="joint_5.0" type="revolute">
    <parent link="link_4.0"/><child link="link_5.0"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_6.0">
    <inertial><origin xyz="0 0 0.0192"/><mass value="0.04"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.0192" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0384"/></geometry></collision>
  </link>
  <joint name="joint_6.0" type="revolute">
    <parent link="link_5.0"/><child link="link_6.0"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_7.0">
    <inertial><origin xyz="0 0 0.01335"/><mass value="0.03"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.00785" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0157"/></geometry></collision>
  </link>
  <joint name="joint_7.0" type="revolute">
    <parent link="link_6.0"/><child link="link_7.0"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_7.0_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="joint_7.0_tip" type="fixed">
    <parent link="link_7.0"/><child link="link_7.0_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <link name="link_8.0">
    <inertial><origin xyz="0 0 0.0082"/><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.0082" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0164"/></geometry></collision>
  </link>
  <joint name="joint_8.0" type="revolute">
    <parent link="base_link"/><child link="link_8.0"/>
    <origin xyz="0 -0.0435 -0.001542" rpy="0.08726646255 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_9.0">
    <inertial><origin xyz="0 0 0.027"/><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.027" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.054"/></geometry></collision>
  </link>
  <joint name="joint_9.0" type="revolute">
    <parent link="link_8.0"/><child link="link_9.0"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_10.0">
    <inertial><origin xyz="0 0 0.0192"/><mass value="0.04"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.0192" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0384"/></geometry></collision>
  </link>
  <joint name="joint_10.0" type="revolute">
    <parent link="link_9.0"/><child link="link_10.0"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_11.0">
    <inertial><origin xyz="0 0 0.01335"/><mass value="0.03"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.00785" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0157"/></geometry></collision>
  </link>
  <joint name="joint_11.0" type="revolute">
    <parent link="link_10.0"/><child link="link_11.0"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_11.0_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="joint_11.0_tip" type="fixed">
    <parent link="link_11.0"/><child link="link_11.0_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <link name="link_12.0">
    <inertial><origin xyz="-0.0179 0.009 0.0145"/><mass value="0.03"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="-0.0179 0.009 0.0145" rpy="0 0 0"/><geometry><box size="0.0358 0.034 0.0455"/></geometry></collision>
  </link>
  <joint name="joint_12.0" type="revolute">
    <parent link="base_link"/><child link="link_12.0"/>
    <origin xyz="-0.0182 0.019333 -0.045987" rpy="0 -1.65806278845 -1.5707963259"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.263" upper="1.396" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_13.0">
    <inertial><origin xyz="0 0 0.00885"/><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.00885" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0177"/></geometry></collision>
  </link>
  <joint name="joint_13.0" type="revolute">
    <parent link="link_12.0"/><child link="link_13.0"/>
    <origin xyz="-0.027 0.005 0.0399" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.105" upper="1.163" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_14.0">
    <inertial><origin xyz="0 0 0.0257"/><mass value="0.04"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.0257" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0514"/></geometry></collision>
  </link>
  <joint name="joint_14.0" type="revolute">
    <parent link="link_13.0"/><child link="link_14.0"/>
    <origin xyz="0 0 0.0177" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.189" upper="1.644" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_15.0">
    <inertial><origin xyz="0 0 0.02115"/><mass value="0.03"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.01565" rpy="0 0 0"/><geometry><box size="0.0196 0.0275 0.0313"/></geometry></collision>
  </link>
  <joint name="joint_15.0" type="revolute">
    <parent link="link_14.0"/><child link="link_15.0"/>
    <origin xyz="0 0 0.0514" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.162" upper="1.719" effort="0.7" velocity="7"/>
  </joint>
  <link name="link_15.0_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="joint_15.0_tip" type="fixed">
    <parent link="link_15.0"/><child link="link_15.0_tip"/>
    <origin xyz="0 0 0.0423" rpy="0 0 0"/>
  </joint>
</robot>
