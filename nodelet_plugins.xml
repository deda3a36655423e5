<library path="lib/libpmfbc_motion_nodelets">
  <class name="pmfbc_motion/ZpetcNodelet" type="pmfbc_motion::ZpetcNodelet" base_class_type="nodelet::Nodelet">
    <description>ZPETC feedforward of one axis: r(k + max_preview) in, r_f(k) out.</description>
  </class>
  <class name="pmfbc_motion/PmfbcNodelet" type="pmfbc_motion::PmfbcNodelet" base_class_type="nodelet::Nodelet">
    <description>Position feedback of one axis (PMFBC or proportional): u(k) = K (r_f(k) - a(k)).</description>
  </class>
  <class name="pmfbc_motion/DdobNodelet" type="pmfbc_motion::DdobNodelet" base_class_type="nodelet::Nodelet">
    <description>Digital disturbance observer of one axis: e(k) = u(k) - Q (D_n v - N_n e).</description>
  </class>
  <class name="pmfbc_motion/AxisChainNodelet" type="pmfbc_motion::AxisChainNodelet" base_class_type="nodelet::Nodelet">
    <description>One axis's ZPETC, PMFBC and DDOB fused in one callback (axis.launch fused:=true): the same loop, one hop from feedback to command.</description>
  </class>
  <class name="pmfbc_motion/DriveBridgeNodelet" type="pmfbc_motion::DriveBridgeNodelet" base_class_type="nodelet::Nodelet">
    <description>The drive bridge: cycle master, simulated or real drives, safety.</description>
  </class>
  <class name="pmfbc_motion/TrajectoryGeneratorNodelet" type="pmfbc_motion::TrajectoryGeneratorNodelet" base_class_type="nodelet::Nodelet">
    <description>The trajectory generator: contours and G-code, every axis's reference max_preview cycles ahead.</description>
  </class>
  <class name="pmfbc_motion/ContourMonitorNodelet" type="pmfbc_motion::ContourMonitorNodelet" base_class_type="nodelet::Nodelet">
    <description>The contour-error monitor: contour and tracking errors per cycle, rviz markers, a report per contour.</description>
  </class>
  <class name="pmfbc_motion/IdentifierNodelet" type="pmfbc_motion::IdentifierNodelet" base_class_type="nodelet::Nodelet">
    <description>/cell/identify: excites each axis through the bridge, fits its velocity loop, writes a plants file.</description>
  </class>
</library>
