# DDS Security the SROS2 way (DDS-free): the ROS_SECURITY_* settings, the keystore layout, checks of an
# enclave's files, and creating a keystore and enclaves (msl-keystore) with OpenSSL.
find_package(OpenSSL REQUIRED)
add_library(msl_security STATIC src/security.cpp src/keystore.cpp)
target_include_directories(msl_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_security PRIVATE OpenSSL::Crypto)
target_compile_features(msl_security PUBLIC cxx_std_17)
