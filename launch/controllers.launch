<!-- The cell's controllers: a nodelet manager with every axis's ZPETC, PMFBC and DDOB nodelets, and
     the cell designer. Axes x and y (the paper's machine), plus z with z:=true and a 3-axis config. -->
<launch>
  <arg name="config" default="$(find pmfbc_motion)/config/dyna1007.yaml"/>
  <arg name="cell" default="cell"/>        <!-- the cell's namespace -->
  <arg name="case" default="vi"/>          <!-- i .. vi -->
  <arg name="z" default="false"/>
  <arg name="state_rate" default="50"/>    <!-- [Hz]; 0 = every cycle -->
  <arg name="max_preview" default="8"/>    <!-- [samples] the trajectory generator's lead -->
  <arg name="switch_lead" default="100"/>  <!-- [cycles] from a new design to its switch -->
  <arg name="blend_cycles" default="100"/> <!-- [cycles] the blocks blend into a new design -->
  <!-- Where identified plants files are written and read (/cell/identify, apply_models) -->
  <arg name="data_dir" default="$(env HOME)/.ros/pmfbc_motion"/>
  <arg name="start_manager" default="true"/>
  <!-- The launch ends when the manager dies (the nodelets are loaded without bonds, axis.launch) -->
  <arg name="manager_required" default="true"/>
  <!-- SCHED_FIFO priority of the manager's threads (scripts/rt_exec; 0 = normal scheduling): in
       realtime mode the controllers must not wait behind other work on a busy core -->
  <arg name="manager_priority" default="0"/>
  <arg name="manager" default="/$(arg cell)/manager"/>
  <arg name="x_command_topic" default="command"/>  <!-- tests put a relay between x's DDOB and the bridge -->
  <arg name="standalone" default="false"/>  <!-- each block its own process (TCPROS) -->
  <arg name="fused" default="false"/>       <!-- each axis's three blocks as one nodelet -->
  <arg name="dispatch" default="inline"/>  <!-- inline or manager (axis.launch) -->
  <!-- The manager's worker threads. Fused, one: the feedback of every axis wakes one thread that
       runs the chains back to back, instead of one wake-up per axis (scripts/lockstep_rate: about
       a quarter more cycles/s here); the separate blocks keep two (x and y in parallel). -->
  <arg name="workers" default="$(eval 1 if fused else 2)"/>

  <group ns="/$(arg cell)">
    <!-- Required: the nodelets are loaded without bonds (axis.launch), so the launch ends when the
         manager dies. -->
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="manager" args="manager" output="screen" required="$(arg manager_required)"
          launch-prefix="$(eval '' if int(manager_priority) == 0 else find('pmfbc_motion') + '/scripts/rt_exec ' + str(manager_priority))">
      <param name="num_worker_threads" value="$(arg workers)"/>
    </node>
    <!-- Started again when it dies (scripts/supervise; the design in force stays in the blocks,
         and the new designer goes on from it); the launch ends only when it cannot start. -->
    <node pkg="pmfbc_motion" type="cell_designer" name="designer" output="screen" required="true"
          launch-prefix="$(find pmfbc_motion)/scripts/supervise">
      <param name="config" value="$(arg config)"/>
      <param name="case" value="$(arg case)"/>
      <param name="max_preview" value="$(arg max_preview)"/>
      <param name="switch_lead" value="$(arg switch_lead)"/>
      <param name="blend_cycles" value="$(arg blend_cycles)"/>
      <rosparam param="blocks" subst_value="true">$(eval '[chain]' if fused else '[zpetc, pmfbc, ddob]')</rosparam>
      <rosparam param="plants_dirs" subst_value="true">[$(find pmfbc_motion)/config/plants, $(arg data_dir)]</rosparam>
    </node>
  </group>

  <include file="$(find pmfbc_motion)/launch/axis.launch">
    <arg name="axis" value="x"/>
    <arg name="cell" value="$(arg cell)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="state_rate" value="$(arg state_rate)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="fused" value="$(arg fused)"/>
    <arg name="dispatch" value="$(arg dispatch)"/>
    <arg name="command_topic" value="$(arg x_command_topic)"/>
  </include>
  <include file="$(find pmfbc_motion)/launch/axis.launch">
    <arg name="axis" value="y"/>
    <arg name="cell" value="$(arg cell)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="state_rate" value="$(arg state_rate)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="fused" value="$(arg fused)"/>
    <arg name="dispatch" value="$(arg dispatch)"/>
  </include>
  <include if="$(arg z)" file="$(find pmfbc_motion)/launch/axis.launch">
    <arg name="axis" value="z"/>
    <arg name="cell" value="$(arg cell)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="state_rate" value="$(arg state_rate)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="fused" value="$(arg fused)"/>
    <arg name="dispatch" value="$(arg dispatch)"/>
  </include>
</launch>
