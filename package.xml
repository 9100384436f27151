<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>attitude_sim</name>
  <version>0.1.0</version>
  <description>Spacecraft attitude simulator (rigid body and gyrostat in a circular orbit with
    gravity gradient) after Wie, Space Vehicle Dynamics and Control, Chapter 6, with MCAP
    recording and an offline book checker.</description>
  <maintainer email="attitude-sim@example.com">attitude_sim maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- every key is a Jazzy package (jazzy/distribution.yaml) or a rosdep key (rosdep/base.yaml,
       rosdep/python.yaml) of ros/rosdistro: test/package/test_package_xml.py checks them against
       test/fixtures/rosdistro_jazzy_keys.yaml -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rosidl_parser</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- the Python `mcap` library has no rosdep key of its own; the pip key mcap-ros2-support
       installs it as its dependency (the mcap_ros2 decoder itself is used by the tests only) -->
  <exec_depend>mcap-ros2-support</exec_depend>
  <!-- the installed pytest plugin (attitude_sim.testing's fixture) imports pytest -->
  <exec_depend>python3-pytest</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-rosbags-pip</test_depend>
  <!-- the reference of the environment models' tests (test/environment/); pyerfa comes with it -->
  <test_depend>python3-astropy</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
