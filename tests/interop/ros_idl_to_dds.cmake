# Rewrites one of our ROS-style IDL files into the form rosidl gives other DDS vendors: every struct inside
# `module dds_` with a trailing underscore (pkg::msg::dds_::Name_), references renamed to match, annotations
# dropped. Usage: cmake -DIN=<file.idl> -DOUT=<file.idl> -P ros_idl_to_dds.cmake
file(READ ${IN} text)
string(REGEX REPLACE "@default *\\([^)]*\\)" "" text "${text}")
string(REGEX REPLACE "([a-z0-9_]+)::msg::([A-Za-z0-9]+)" "\\1::msg::dds_::\\2_" text "${text}")
string(REGEX REPLACE "struct ([A-Za-z0-9]+) *\\{([^}]*)\\};" "module dds_ { struct \\1_ {\\2}; };" text "${text}")
file(WRITE ${OUT} "${text}")
