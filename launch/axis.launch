<!-- One axis's controller nodelets (ZPETC, PMFBC, DDOB) in namespace /cell/<axis>, loaded into a
     running nodelet manager. -->
<launch>
  <arg name="axis"/>
  <arg name="manager" default="/cell/manager"/>
  <arg name="state_rate" default="50"/>  <!-- [Hz] block states for rostopic; 0 = every cycle -->
  <arg name="command_topic" default="command"/>  <!-- where the DDOB publishes the drive command -->

  <group ns="/cell/$(arg axis)">
    <node pkg="nodelet" type="nodelet" name="zpetc" args="load pmfbc_motion/ZpetcNodelet $(arg manager)" output="screen">
      <param name="axis" value="$(arg axis)"/>
      <param name="state_rate" value="$(arg state_rate)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="pmfbc" args="load pmfbc_motion/PmfbcNodelet $(arg manager)" output="screen">
      <param name="axis" value="$(arg axis)"/>
      <param name="state_rate" value="$(arg state_rate)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="ddob" args="load pmfbc_motion/DdobNodelet $(arg manager)" output="screen">
      <remap from="command" to="$(arg command_topic)"/>
      <param name="axis" value="$(arg axis)"/>
      <param name="state_rate" value="$(arg state_rate)"/>
    </node>
  </group>
</launch>
