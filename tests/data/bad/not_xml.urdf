robot name="broken"
  <link name="base_link">
</robot>
