<?xml version="1.0"?>
<package format="2">
  <name>pmfbc_motion</name>
  <version>0.1.0</version>
  <description>
    Multiaxis motion control for CNC machining centers after Yeh and Hsu, "Perfectly Matched
    Feedback Control and Its Integrated Design for Multiaxis Motion Systems" (ASME JDSMC 2004):
    perfectly matched feedback (PMFBC), a digital disturbance observer for nonminimum-phase plants
    (DDOB) and optimal ZPETC feedforward, with a ROS-free design and control core.
  </description>
  <maintainer email="maintainers@pmfbc-motion.org">pmfbc_motion maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>eigen</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>visualization_msgs</depend>
  <depend>yaml-cpp</depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
