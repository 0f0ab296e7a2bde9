<robot name="two_parents">
  <link name="base"/>
  <link name="arm"/>
  <link name="wheel"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
  <joint name="arm_joint" type="fixed"><parent link="base"/><child link="arm"/></joint>
  <joint name="spin" type="continuous">
    <origin xyz="0 0.2 0.1"/><parent link="base"/><child link="wheel"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="spin_again" type="continuous">
    <origin xyz="0 -0.2 0.1"/><parent link="arm"/><child link="wheel"/><axis xyz="0 1 0"/>
  </joint>
</robot>
