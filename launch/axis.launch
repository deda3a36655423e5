<!-- One axis's controller nodelets (ZPETC, PMFBC, DDOB) in namespace /<cell>/<axis>, loaded into a
     running nodelet manager; with fused:=true the three as one nodelet (AxisChainNodelet, "chain":
     the same loop and topics, one hop from feedback to command instead of three). -->
<launch>
  <arg name="axis"/>
  <arg name="cell" default="cell"/>  <!-- the cell's namespace -->
  <arg name="config" default="$(find pmfbc_motion)/config/dyna1007.yaml"/>  <!-- every design is checked on its models -->
  <arg name="manager" default="/$(arg cell)/manager"/>
  <arg name="state_rate" default="50"/>  <!-- [Hz] block states for rostopic; 0 = every cycle -->
  <arg name="command_topic" default="command"/>  <!-- where the DDOB publishes the drive command -->
  <!-- true: each block a process of its own (nodelet standalone), talking TCPROS: what a plain ROS
       stack gets, for the pipeline-latency comparison -->
  <arg name="standalone" default="false"/>
  <arg name="fused" default="false"/>
  <!-- manager: the callbacks on the manager's worker threads; inline: on the thread that delivers
       each message (the bridge's, for the feedback: no hand-off; AxisBlockRos) -->
  <arg name="dispatch" default="inline"/>
  <arg name="how" value="$(eval 'standalone' if standalone else 'load')"/>
  <!-- No bond between a loader process and the manager: on a busy machine the bond's heartbeat
       can miss its timeout and the manager then silently unloads a controller (seen in the
       lockstep tests). The manager is required instead (controllers.launch), and so is every
       loader: one whose nodelet cannot load (a parameter wrong: its FATAL line says which) ends,
       and the launch with it. -->
  <arg name="where" value="$(eval '' if standalone else manager + ' --no-bond')"/>

  <group ns="/$(arg cell)/$(arg axis)">
    <node if="$(arg fused)" pkg="nodelet" type="nodelet" name="chain" args="$(arg how) pmfbc_motion/AxisChainNodelet $(arg where)" output="screen" required="true">
      <remap from="command" to="$(arg command_topic)"/>
      <param name="axis" value="$(arg axis)"/>
      <param name="config" value="$(arg config)"/>
      <param name="state_rate" value="$(arg state_rate)"/>
      <param name="dispatch" value="$(arg dispatch)"/>
    </node>
  </group>
  <group unless="$(arg fused)" ns="/$(arg cell)/$(arg axis)">
    <node pkg="nodelet" type="nodelet" name="zpetc" args="$(arg how) pmfbc_motion/ZpetcNodelet $(arg where)" output="screen" required="true">
      <param name="axis" value="$(arg axis)"/>
      <param name="config" value="$(arg config)"/>
      <param name="state_rate" value="$(arg state_rate)"/>
      <param name="dispatch" value="$(arg dispatch)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="pmfbc" args="$(arg how) pmfbc_motion/PmfbcNodelet $(arg where)" output="screen" required="true">
      <param name="axis" value="$(arg axis)"/>
      <param name="config" value="$(arg config)"/>
      <param name="state_rate" value="$(arg state_rate)"/>
      <param name="dispatch" value="$(arg dispatch)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="ddob" args="$(arg how) pmfbc_motion/DdobNodelet $(arg where)" output="screen" required="true">
      <remap from="command" to="$(arg command_topic)"/>
      <param name="axis" value="$(arg axis)"/>
      <param name="config" value="$(arg config)"/>
      <param name="state_rate" value="$(arg state_rate)"/>
      <param name="dispatch" value="$(arg dispatch)"/>
    </node>
  </group>
</launch>
