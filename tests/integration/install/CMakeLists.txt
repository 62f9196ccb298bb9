# The .deb built, unpacked into a scratch root and run (its dataset.yaml in real time: label realtime), and
# its systemd unit verified.
find_program(MSL_SYSTEMD_ANALYZE systemd-analyze)
find_program(MSL_DPKG_DEB dpkg-deb)
if(MSL_SYSTEMD_ANALYZE AND MSL_DPKG_DEB AND TARGET msl-launch)
  add_test(NAME integration.install_deb
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR}/../shared/datasets/keeper_lob_s101 106)
  set_tests_properties(integration.install_deb PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS realtime)
else()
  message(STATUS "install test: systemd-analyze or dpkg-deb missing (scripts/setup.sh installs them)")
endif()
