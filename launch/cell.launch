<!-- The whole simulated cell: the cell designer and every axis's ZPETC, PMFBC and DDOB nodelets,
     the drive bridge with the simulated DYNA 1007 axes, the trajectory generator and the contour
     monitor, all in one nodelet manager (zero-copy). With run:=true, cell_run runs the contours
     of `contours` for every case of `cases`, prints each report, and ends the launch.

       roslaunch pmfbc_motion cell.launch                          # cell up, idle: use rostopic,
                                                                   # rosservice call /cell/trajectory/run
       roslaunch pmfbc_motion cell.launch run:=true case:=vi contour:=circle feed:=5000
       roslaunch pmfbc_motion cell.launch run:=true gcode:=circle_30mm.ngc  # from program_dirs
       roslaunch pmfbc_motion cell.launch rviz:=true               # with rviz (rviz/cell.rviz)
       roslaunch pmfbc_motion cell.launch backend:=hal             # through LinuxCNC HAL: the
                                                                   # test machine of hal/sim_machine.hal,
                                                                   # or hal_file:="" with your own HAL
       roslaunch pmfbc_motion cell.launch cell:=mill1              # the whole cell under /mill1 -->
<launch>
  <!-- The cell's namespace: every node, topic and service of the cell under /<cell>; its tf frames
       <cell>/machine and <cell>/tool, and in lockstep its sim clock on /<cell>/clock (for the
       default cell: machine, tool and /clock), so that cells side by side never mix -->
  <arg name="cell" default="cell"/>
  <arg name="frame_prefix" default="$(eval '' if str(cell) == 'cell' else str(cell) + '/')"/>
  <arg name="clock" default="$(eval '/clock' if str(cell) == 'cell' else '/' + str(cell) + '/clock')"/>
  <arg name="backend" default="simulated"/>     <!-- simulated or hal (LinuxCNC HAL, hal/README.md) -->
  <arg name="hal_file" default="$(find pmfbc_motion)/hal/sim_machine.hal"/>  <!-- backend hal: a
       HAL session started for the cell; "" = HAL is run by you (LinuxCNC, halrun) -->
  <arg name="servo_period" default="1000000"/>  <!-- [ns] of hal_file's servo thread -->
  <arg name="watchdog_periods" default="10"/>   <!-- of hal_file's pmfbc_bridge -->
  <arg name="config" default="$(eval find('pmfbc_motion') + ('/config/dyna1007_hal.yaml' if backend == 'hal' else '/config/dyna1007.yaml'))"/>
  <arg name="case" default="vi"/>               <!-- i .. vii, pid_ff, ... -->
  <arg name="mode" default="lockstep"/>         <!-- lockstep (simulation) or realtime -->
  <arg name="z" default="false"/>               <!-- a Z axis: with config:=.../dyna1007_3axis.yaml -->
  <arg name="rviz" default="false"/>
  <arg name="run" default="false"/>             <!-- run contours with cell_run, then end -->
  <arg name="contour" default="circle"/>        <!-- circle (30 mm) or line (100 mm at 45 deg) -->
  <arg name="feed" default="5000"/>             <!-- [mm/min] -->
  <arg name="cases" default="[$(arg case)]"/>   <!-- cell_run: every case of this list ... -->
  <!-- a G-code program for cell_run instead of contour and feed: a file of program_dirs -->
  <arg name="gcode" default=""/>
  <arg name="contours" default="$(eval '[gcode:' + str(gcode) + ']' if str(gcode) != '' else '[' + str(contour) + ':' + str(feed) + ']')"/>  <!-- ... on every contour -->
  <arg name="csv" default=""/>                  <!-- cell_run appends a row per report here -->
  <arg name="ignore_axes" default=""/>          <!-- cell_run: a program's axes to leave out (Z) -->
  <arg name="record_dir" default=""/>           <!-- the monitor writes a CSV per contour here -->
  <arg name="data_dir" default="$(env HOME)/.ros/pmfbc_motion"/>  <!-- identified plants files -->
  <arg name="program_dirs" default="[$(find pmfbc_motion)/programs]"/>  <!-- G-code files run from -->
  <arg name="tool_table" default="$(find pmfbc_motion)/config/tools.tbl"/>  <!-- M6, G43, G41 -->
  <arg name="record" default=""/>               <!-- the bridge writes the feedback stream here -->
  <arg name="magnification" default="100"/>     <!-- of the error in rviz -->
  <arg name="max_preview" default="8"/>
  <!-- [cycles] from a new design to the cycle every axis switches at (the bridge's reserve_switch:
       in lockstep it holds that cycle until every block has the design, so any lead is on time) -->
  <arg name="switch_lead" default="100"/>
  <arg name="cycles" default="0"/>              <!-- the bridge stops after this many; 0 = runs -->
  <arg name="cpu_dma_latency" default="0"/>     <!-- [us] realtime, hal: idle CPUs poll; -1: halt -->
  <arg name="standalone" default="false"/>      <!-- the blocks as processes of their own (TCPROS) -->
  <arg name="manager_required" default="true"/> <!-- false: the launch outlives the manager (tests) -->
  <arg name="fused" default="false"/>           <!-- each axis's ZPETC, PMFBC and DDOB as one
       nodelet (AxisChainNodelet): the same loop, one hop per cycle instead of three -->
  <!-- The controllers' callbacks: inline (on the thread that delivers each message: the bridge's
       feedback is computed on the bridge's thread, no hand-off) or manager (its worker threads) -->
  <arg name="dispatch" default="inline"/>
  <!-- [cycles] the generator's references run ahead of the next cycle's need (the chain and the
       PMFBC block hold them until their cycle): its thread is then off the cycle's path -->
  <arg name="lead" default="4"/>

  <param name="/use_sim_time" value="$(eval mode == 'lockstep' and backend != 'hal')"/>
  <!-- Every node of the cell publishes and reads its sim clock on the cell's clock topic -->
  <remap if="$(eval str(clock) != '/clock')" from="/clock" to="$(arg clock)"/>

  <node if="$(eval backend == 'hal' and hal_file != '')" pkg="pmfbc_motion" type="hal_machine"
        name="hal" args="$(arg hal_file) $(arg servo_period) $(arg watchdog_periods)"
        output="screen" required="true"/>

  <include file="$(find pmfbc_motion)/launch/controllers.launch">
    <arg name="cell" value="$(arg cell)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="case" value="$(arg case)"/>
    <arg name="z" value="$(arg z)"/>
    <arg name="max_preview" value="$(arg max_preview)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="manager_required" value="$(arg manager_required)"/>
    <arg name="data_dir" value="$(arg data_dir)"/>
    <arg name="fused" value="$(arg fused)"/>
    <arg name="dispatch" value="$(arg dispatch)"/>
    <arg name="manager_priority" value="$(eval 70 if mode == 'realtime' or backend == 'hal' else 0)"/>
    <arg name="switch_lead" value="$(arg switch_lead)"/>
  </include>
  <include file="$(find pmfbc_motion)/launch/bridge.launch">
    <arg name="cell" value="$(arg cell)"/>
    <arg name="frame_prefix" value="$(arg frame_prefix)"/>
    <arg name="backend" value="$(arg backend)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="cycles" value="$(arg cycles)"/>
    <arg name="cpu_dma_latency" value="$(arg cpu_dma_latency)"/>
    <arg name="blocks" value="$(eval '[chain]' if fused else '[zpetc, pmfbc, ddob]')"/>
  </include>
  <include file="$(find pmfbc_motion)/launch/trajectory.launch">
    <arg name="cell" value="$(arg cell)"/>
    <arg name="frame_prefix" value="$(arg frame_prefix)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="program_dirs" value="$(arg program_dirs)"/>
    <arg name="tool_table" value="$(arg tool_table)"/>
    <arg name="max_preview" value="$(arg max_preview)"/>
    <arg name="lead" value="$(arg lead)"/>
  </include>

  <group ns="/$(arg cell)">
    <node pkg="nodelet" type="nodelet" name="monitor" args="load pmfbc_motion/ContourMonitorNodelet /$(arg cell)/manager --no-bond" output="screen" required="true">
      <param name="config" value="$(arg config)"/>
      <param name="magnification" value="$(arg magnification)"/>
      <param name="frame_id" value="$(arg frame_prefix)machine"/>
      <param name="record_dir" value="$(arg record_dir)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="identifier" args="load pmfbc_motion/IdentifierNodelet /$(arg cell)/manager --no-bond" output="screen" required="true">
      <param name="config" value="$(arg config)"/>
      <param name="plot_script" value="$(find pmfbc_motion)/scripts/identify_plot.py"/>
      <param name="data_dir" value="$(arg data_dir)"/>
    </node>
    <node if="$(arg run)" pkg="pmfbc_motion" type="cell_run" name="run" output="screen" required="true">
      <rosparam param="cases" subst_value="true">$(arg cases)</rosparam>
      <rosparam param="contours" subst_value="true">$(arg contours)</rosparam>
      <param name="csv" value="$(arg csv)"/>
      <param name="ignore_axes" value="$(arg ignore_axes)"/>
    </node>
    <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find pmfbc_motion)/rviz/cell.rviz"/>
  </group>
</launch>
