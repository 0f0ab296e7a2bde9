<robot name="broken">
  <link name="base"/>
  <joint name="j" type="continuous">
    <parent link="base"/>
</robot>
