# End-to-end tests through a real ROS master (rosmaster --core on a free port), built with the ROS part.
if(SPBD_WITH_ROS)
  add_executable(spbd_ros_tests ros_test.cpp across_machines_test.cpp)
  target_compile_definitions(spbd_ros_tests PRIVATE SPBD_EXE="$<TARGET_FILE:spbd>" SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   SPBD_ROS_PY="${SPBD_ROS_PY}")
  target_link_libraries(spbd_ros_tests PRIVATE spbd_warnings GTest::gtest_main PkgConfig::httplib nlohmann_json::nlohmann_json)
  add_dependencies(spbd_ros_tests spbd spbd_msgs_generated)
  gtest_discover_tests(spbd_ros_tests TEST_PREFIX "ros." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endif()
