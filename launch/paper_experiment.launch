<!-- The paper's experiment (Sec. 4, Tables 1-4) through the ROS stack: cases (i)-(vi) on the four
     contours (30 mm circle and 100 mm line at 45 deg, 5 and 0.6 m/min) on the simulated cell in
     lockstep, one launch: cell_run selects each case on the running cell, prints each report and
     ends the launch. scripts/paper_experiment and scripts/bench_pipeline.py run it. -->
<launch>
  <arg name="csv" default=""/>         <!-- a row per report -->
  <arg name="record_dir" default=""/>  <!-- the monitor's CSV per contour -->
  <arg name="fused" default="false"/>
  <arg name="cell" default="cell"/>    <!-- the cell's namespace -->
  <include file="$(find pmfbc_motion)/launch/cell.launch">
    <arg name="cell" value="$(arg cell)"/>
    <arg name="run" value="true"/>
    <arg name="case" value="i"/>
    <arg name="cases" value="[i, ii, iii, iv, v, vi]"/>
    <arg name="contours" value="[circle:5000, line:5000, circle:600, line:600]"/>
    <arg name="csv" value="$(arg csv)"/>
    <arg name="record_dir" value="$(arg record_dir)"/>
    <arg name="fused" value="$(arg fused)"/>
  </include>
</launch>
