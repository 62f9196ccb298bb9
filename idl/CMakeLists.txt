# C++ types from idl/<pkg>/msg/*.idl with fastddsgen -typeros2: one library per package, registered DDS type names
# pkg::msg::dds_::Name_. -cs: ROS field names such as `pose` of type `Pose` clash in the default case-insensitive
# mode. Each .idl is generated into its own scratch folder (fastddsgen also writes the files of
# included types there) and only its own four files are copied into gen/<pkg>/msg/, so parallel rules never write
# the same file.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(MSL_IDL_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
set(MSL_GEN_ROOT ${CMAKE_BINARY_DIR}/gen)

function(msl_idl_package pkg)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  file(GLOB idl_files CONFIGURE_DEPENDS ${MSL_IDL_ROOT}/${pkg}/msg/*.idl)
  set(out_dir ${MSL_GEN_ROOT}/${pkg}/msg)
  file(MAKE_DIRECTORY ${out_dir})
  set(sources)
  foreach(idl ${idl_files})
    get_filename_component(name ${idl} NAME_WE)
    set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch/${pkg}/${name})
    set(outs ${out_dir}/${name}.h ${out_dir}/${name}.cxx ${out_dir}/${name}PubSubTypes.h
             ${out_dir}/${name}PubSubTypes.cxx)
    add_custom_command(
      OUTPUT ${outs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${scratch}
      COMMAND ${FASTDDSGEN} -cs -typeros2 -replace -I ${MSL_IDL_ROOT} -d ${scratch} ${idl} > ${scratch}.log
      COMMAND ${CMAKE_COMMAND} -E copy ${scratch}/${name}.h ${scratch}/${name}.cxx ${scratch}/${name}PubSubTypes.h
              ${scratch}/${name}PubSubTypes.cxx ${out_dir}
      DEPENDS ${idl}
      COMMENT "fastddsgen ${pkg}/msg/${name}.idl"
      VERBATIM)
    list(APPEND sources ${out_dir}/${name}.cxx ${out_dir}/${name}PubSubTypes.cxx)
  endforeach()
  add_library(msl_${pkg} STATIC ${sources})
  target_include_directories(msl_${pkg} PUBLIC ${MSL_GEN_ROOT})
  target_link_libraries(msl_${pkg} PUBLIC fastrtps fastcdr)
  foreach(dep ${ARG_DEPENDS})
    target_link_libraries(msl_${pkg} PUBLIC msl_${dep})
  endforeach()
  # Generated code is not ours to warn about.
  target_compile_options(msl_${pkg} PRIVATE -w)
  set_target_properties(msl_${pkg} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

msl_idl_package(builtin_interfaces)
msl_idl_package(std_msgs DEPENDS builtin_interfaces)
msl_idl_package(geometry_msgs DEPENDS std_msgs)
msl_idl_package(sensor_msgs DEPENDS geometry_msgs std_msgs)
msl_idl_package(nav_msgs DEPENDS geometry_msgs std_msgs)
msl_idl_package(tf2_msgs DEPENDS geometry_msgs)
msl_idl_package(visualization_msgs DEPENDS geometry_msgs std_msgs sensor_msgs builtin_interfaces)
msl_idl_package(diagnostic_msgs DEPENDS std_msgs)
msl_idl_package(msl_msgs DEPENDS geometry_msgs std_msgs sensor_msgs builtin_interfaces)
msl_idl_package(rmw_dds_common)

# Everything a node may need.
add_library(msl_msgs_all INTERFACE)
target_link_libraries(msl_msgs_all INTERFACE msl_builtin_interfaces msl_std_msgs msl_geometry_msgs msl_sensor_msgs
                                            msl_nav_msgs msl_tf2_msgs msl_visualization_msgs msl_diagnostic_msgs
                                            msl_msl_msgs msl_rmw_dds_common)
