// Names in the cell's namespace. A whole cell lives under one namespace (`cell:=NAME` on the launch
// files, /cell by default): the bridge, the designer, the generator and the monitor in it, each
// axis's blocks in <cell>/<axis>. Nothing hard-codes /cell, so two cells share one ROS graph.
#pragma once

#include <ros/names.h>
#include <ros/node_handle.h>

#include <string>

namespace pmfbc_motion {

// The cell's namespace seen from a node handle of one of its axes (<cell>/<axis>).
inline std::string cellOfAxis(const ros::NodeHandle& axis_nh) {
  return ros::names::parentNamespace(axis_nh.getNamespace());
}

// The diagnostics hardware id of a cell's namespace: "/mill1" -> "mill1" (the root: "root").
inline std::string hardwareId(const std::string& ns) {
  const std::string id = ns.empty() || ns[0] != '/' ? ns : ns.substr(1);
  return id.empty() ? "root" : id;
}

}  // namespace pmfbc_motion
