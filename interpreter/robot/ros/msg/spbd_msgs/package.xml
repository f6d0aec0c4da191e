<?xml version="1.0"?>
<package format="2">
  <name>spbd_msgs</name>
  <version>0.1.0</version>
  <description>The messages of spbd's ROS robots: the fiducials a robot's finder sees.</description>
  <maintainer email="spbd@localhost">spbd</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>std_msgs</depend>
</package>
