# camera_driver's video source as a real process: a video written with OpenCV, frames checked over DDS.
if(NOT (TARGET msl_camera_driver AND TARGET msl_ball_detector))
  return()
endif()
add_executable(msl_test_video_writer video_writer.cpp)
target_link_libraries(msl_test_video_writer PRIVATE msl_scene opencv_videoio opencv_imgcodecs opencv_core)
add_executable(msl_test_image_listener image_listener.cpp)
target_link_libraries(msl_test_image_listener PRIVATE msl_runtime)
set(cam_here ${CMAKE_CURRENT_SOURCE_DIR})
set(cam_bin $<TARGET_FILE_DIR:msl_camera_driver>)
add_test(NAME integration.camera_video_source
         COMMAND ${cam_here}/video_source.sh ${cam_bin} 80 ${CMAKE_SOURCE_DIR}/config)
set_tests_properties(integration.camera_video_source PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
# Pacing at the source's rate (10 and 60 fps synthetic cameras): wall-clock arrival intervals, real time.
add_test(NAME integration.camera_pacing COMMAND ${cam_here}/camera_pacing.sh ${cam_bin} ${CMAKE_SOURCE_DIR}/config 81)
set_tests_properties(integration.camera_pacing PROPERTIES TIMEOUT 90 RUN_SERIAL TRUE LABELS realtime)
