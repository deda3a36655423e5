<!-- The trajectory generator as a nodelet in the cell's manager: contours and G-code on
     /<cell>/trajectory/run, every axis's reference max_preview cycles ahead of the bridge. -->
<launch>
  <arg name="config" default="$(find pmfbc_motion)/config/dyna1007.yaml"/>
  <arg name="cell" default="cell"/>      <!-- the cell's namespace -->
  <arg name="frame_prefix" default="$(eval '' if str(cell) == 'cell' else str(cell) + '/')"/>
  <arg name="manager" default="/$(arg cell)/manager"/>
  <arg name="max_preview" default="8"/>  <!-- [samples] as the designer's -->
  <arg name="lead" default="1"/>         <!-- [cycles] references sent ahead of max_preview -->
  <arg name="program_dirs" default="[$(find pmfbc_motion)/programs]"/>  <!-- G-code files run from -->
  <arg name="tool_table" default="$(find pmfbc_motion)/config/tools.tbl"/>  <!-- LinuxCNC format -->

  <group ns="/$(arg cell)">
    <node pkg="nodelet" type="nodelet" name="trajectory_generator" args="load pmfbc_motion/TrajectoryGeneratorNodelet $(arg manager) --no-bond" output="screen" required="true">
      <param name="config" value="$(arg config)"/>
      <param name="max_preview" value="$(arg max_preview)"/>
      <param name="lead" value="$(arg lead)"/>
      <param name="frame_id" value="$(arg frame_prefix)machine"/>
      <rosparam param="program_dirs" subst_value="true">$(arg program_dirs)</rosparam>
      <param name="tool_table" value="$(arg tool_table)"/>
    </node>
  </group>
</launch>
