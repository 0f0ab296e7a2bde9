<robot name="bad_radius">
  <link name="base"/>
  <link name="left"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0" length="0.02"/></geometry></collision></link>
  <link name="right"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="-0.1" length="0.02"/></geometry></collision></link>
  <joint name="left_spin" type="continuous">
    <origin xyz="0 0.2 0.1"/><parent link="base"/><child link="left"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="right_spin" type="continuous">
    <origin xyz="0 -0.2 0.1"/><parent link="base"/><child link="right"/><axis xyz="0 1 0"/>
  </joint>
</robot>
