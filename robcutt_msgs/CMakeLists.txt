cmake_minimum_required(VERSION 3.16)
project(robcutt_msgs)

find_package(ament_cmake REQUIRED)
find_package(ament_cmake_python REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/FinCommand.msg"
  "msg/HelicalPath.msg"
  "msg/GuidanceSetpoint.msg"
  "msg/ControllerState.msg"
  "msg/StepRecord.msg"
  "action/FollowHelix.action"
  DEPENDENCIES std_msgs geometry_msgs action_msgs
)

# Shared Python helpers of all robcutt packages: robcutt_common is ROS-free (parameter
# specs, topics, conversions), robcutt_ros the rclpy half (node main, managed node, QoS).
ament_python_install_package(robcutt_common)
ament_python_install_package(robcutt_ros)

if(BUILD_TESTING)
  # `colcon test`: the Python of this package (every folder below this one) through the
  # same linters as the ament_python packages, with the same docstring choice (summary
  # on the first line, D212 instead of D213; see README, "Tests and linters").
  find_package(ament_cmake_flake8 REQUIRED)
  find_package(ament_cmake_pep257 REQUIRED)
  ament_flake8()
  ament_pep257(--add-ignore D213 --add-select D212)
endif()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
