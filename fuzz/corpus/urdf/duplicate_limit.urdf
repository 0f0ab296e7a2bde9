<robot name="duplicate_limit">
  <!-- A youBot-style joint with two <limit> children: ROS's parser reads the first. -->
  <link name="base"/>
  <link name="carrier"/>
  <link name="wheel"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
  <joint name="steer" type="revolute">
    <origin xyz="0.1 0 0.1"/><parent link="base"/><child link="carrier"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
    <limit lower="-2" upper="2" effort="10" velocity="5"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="carrier"/><child link="wheel"/><axis xyz="0 1 0"/>
  </joint>
</robot>
