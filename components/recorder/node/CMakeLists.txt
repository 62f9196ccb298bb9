# Thin DDS side: raw type support, a raw participant, the recorder and player nodes, and msl-export.
add_library(msl_recorder_dds STATIC raw_type.cpp raw_participant.cpp)
target_include_directories(msl_recorder_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(msl_recorder_dds PUBLIC msl_recorder_core msl_runtime)

add_executable(msl_recorder recorder_main.cpp recorder_node.cpp)
target_link_libraries(msl_recorder PRIVATE msl_recorder_dds)

add_executable(msl_player player_main.cpp player_node.cpp)
target_link_libraries(msl_player PRIVATE msl_recorder_dds)

# msl-export decodes with the generated types (Fast CDR only; it creates no DDS entity).
add_library(msl_recorder_export STATIC exporter.cpp)
target_include_directories(msl_recorder_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The nav fuser's parameter loader reads the wheel geometry, encoder and gyro noise that no topic carries.
target_link_libraries(msl_recorder_export PUBLIC msl_recorder_core msl_msgs_all msl_nav_fuser_params msl_dataset opencv_imgcodecs
                                                 opencv_imgproc)
add_executable(msl-export export_main.cpp)
target_link_libraries(msl-export PRIVATE msl_recorder_export)
# Default --nav-config: config/nav_fuser.yaml of this source tree (as msl-eval resolves its --config-dir).
target_compile_definitions(msl-export PRIVATE MSL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
