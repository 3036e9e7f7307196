<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>sail_sim</name>
  <version>0.1.0</version>
  <description>sailbot sailboat physics and environment core (numpy), velocity prediction, sim_node and sensor-emulator nodes</description>
  <maintainer email="sailbot@example.org">sailbot developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>sail_msgs_py</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- met-ocean field files (sail_sim.fields); pip-only keys like python3-rosbags -->
  <exec_depend>python3-eccodes-pip</exec_depend>
  <exec_depend>python3-cfgrib-pip</exec_depend>
  <exec_depend>python3-xarray-pip</exec_depend>
  <exec_depend>python3-netcdf4-pip</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
