<?xml version="1.0"?>
<!-- not well-formed XML: the link element is never closed (tests/data/bad/robot_does_not_parse.yaml) -->
<robot name="broken">
  <link name="base">
</robot>
