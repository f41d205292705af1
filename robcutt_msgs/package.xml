<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>robcutt_msgs</name>
  <version>0.2.0</version>
  <description>Interfaces of the robcutt helical path-following stack (RobCutt-II), and two
    shared Python packages: robcutt_common, ROS-free (parameter specs, topic names,
    conversions, stamp join, diagnostics rules, isolation; standard library only), and
    robcutt_ros, the rclpy half (node main(), managed-node base, ROS parameter binding,
    QoS profiles, sourced subscriptions).</description>
  <maintainer email="robcutt@example.org">robcutt developers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>ament_cmake_python</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>action_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>
  <!-- robcutt_ros (robcutt_common needs none of these) -->
  <exec_depend>rclpy</exec_depend>                <!-- every module -->
  <exec_depend>rcl_interfaces</exec_depend>       <!-- lifecycle, ros_params -->
  <exec_depend>lifecycle_msgs</exec_depend>       <!-- lifecycle (rclpy.lifecycle) -->
  <exec_depend>diagnostic_msgs</exec_depend>      <!-- lifecycle -->
  <exec_depend>ament_index_python</exec_depend>   <!-- node_main (the node's config for help) -->
  <exec_depend>python3-yaml</exec_depend>         <!-- node_main -->

  <test_depend>ament_cmake_flake8</test_depend>
  <test_depend>ament_cmake_pep257</test_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
