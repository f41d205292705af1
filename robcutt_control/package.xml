<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>robcutt_control</name>
  <version>0.1.0</version>
  <description>ADRC surge, heading and depth controllers and fuzzy fin allocation for RobCutt-II.</description>
  <maintainer email="robcutt@example.org">robcutt developers</maintainer>
  <license>Apache-2.0</license>

  <depend>robcutt_msgs</depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>robcutt_sim</exec_depend>  <!-- config/vehicle.yaml: the fin driver's rate limits -->

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
