<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>sail_drivers</name>
  <version>0.1.0</version>
  <description>sailbot NMEA 0183 and HMC6343 codecs, serial_bridge_node, nmea_driver_node and the virtual microcontroller</description>
  <maintainer email="sailbot@example.org">sailbot developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>sail_msgs_py</exec_depend>
  <exec_depend>sail_pilot</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-serial</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-pynmea2</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
