<robot name="one_wheel_across">
  <!-- A tricycle-like base whose rear wheel joint lacks its <axis>: the front wheel is
       found, the rear one is not, and the load says why. -->
  <link name="base"/>
  <link name="front"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
  <link name="rear"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
  <joint name="front_spin" type="continuous">
    <origin xyz="0.2 0 0.1"/><parent link="base"/><child link="front"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_spin" type="continuous">
    <origin xyz="-0.2 0 0.1"/><parent link="base"/><child link="rear"/>
  </joint>
</robot>
