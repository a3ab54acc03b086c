<?xml version="1.0"?>
<!-- Lets roslaunch find dsvio_node: the build copies this file, the launch files and links to the
     executables into <build>/ros_package/dsvio (add <build>/ros_package to ROS_PACKAGE_PATH). -->
<package format="2">
  <name>dsvio</name>
  <version>0.1.0</version>
  <description>DS-VIO stereo visual-inertial odometry as a ROS1 node</description>
  <maintainer email="maintainers@example.com">dsvio maintainers</maintainer>
  <license>BSD</license>
  <exec_depend>roscpp</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
</package>
