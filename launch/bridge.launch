<!-- The drive bridge (cycle master) with the simulated DYNA 1007 axes, as a nodelet in the cell's
     manager. mode:=lockstep (simulation, tests: /clock, as fast as the controllers) or realtime;
     backend:=hal drives LinuxCNC HAL pins through hal/pmfbc_bridge.comp (its servo thread is the
     clock). -->
<launch>
  <arg name="backend" default="simulated"/>
  <arg name="cell" default="cell"/>           <!-- the cell's namespace -->
  <!-- tf frames <frame_prefix>machine and <frame_prefix>tool under world -->
  <arg name="frame_prefix" default="$(eval '' if str(cell) == 'cell' else str(cell) + '/')"/>
  <arg name="config" default="$(find pmfbc_motion)/config/dyna1007.yaml"/>
  <arg name="mode" default="lockstep"/>
  <arg name="manager" default="/$(arg cell)/manager"/>
  <arg name="cycles" default="0"/>            <!-- stop after this many cycles; 0 = run -->
  <arg name="record" default=""/>             <!-- file for the feedback stream -->
  <arg name="command_timeout" default="2.0"/> <!-- [s] lockstep: wall time, long enough for a busy machine -->
  <arg name="min_feedback_subscribers" default="1"/>
  <!-- [us] realtime and hal: the CPUs' wake-up latency while the bridge runs (0: idle CPUs poll);
       -1: no request -->
  <arg name="cpu_dma_latency" default="0"/>
  <!-- the controller blocks of every axis whose design acknowledgements the bridge waits for -->
  <arg name="blocks" default="[zpetc, pmfbc, ddob]"/>

  <group ns="/$(arg cell)">
    <node pkg="nodelet" type="nodelet" name="bridge" args="load pmfbc_motion/DriveBridgeNodelet $(arg manager) --no-bond" output="screen" required="true">
      <param name="config" value="$(arg config)"/>
      <param name="backend" value="$(arg backend)"/>
      <param name="mode" value="$(arg mode)"/>
      <param name="cycles" value="$(arg cycles)"/>
      <param name="record" value="$(arg record)"/>
      <param name="command_timeout" value="$(arg command_timeout)"/>
      <param name="min_feedback_subscribers" value="$(arg min_feedback_subscribers)"/>
      <param name="cpu_dma_latency" value="$(arg cpu_dma_latency)"/>
      <param name="machine_frame" value="$(arg frame_prefix)machine"/>
      <param name="tool_frame" value="$(arg frame_prefix)tool"/>
      <rosparam param="blocks" subst_value="true">$(arg blocks)</rosparam>
    </node>
  </group>
</launch>
