<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>msl_msgs</name>
  <version>0.1.0</version>
  <description>
    Ball perception messages of the MSL 3D ball trajectory system: ball candidates in the
    image, estimated ball tracks (ML fit + EKF, predicted impact and goal crossing) and the
    simulator's ground truth. The same types are used over plain Fast DDS through the .idl
    files beside the .msg files.
  </description>
  <maintainer email="msl-ball@example.com">MSL ball trajectory team</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
