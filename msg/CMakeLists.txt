cmake_minimum_required(VERSION 3.8)
project(mats_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

# Every interface file is listed explicitly (no globbing), so adding a message is a reviewed change.
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/VehicleState.msg"
  "msg/PhaseEvent.msg"
  "msg/GuidanceQuery.msg"
  "msg/GuidanceCommand.msg"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
