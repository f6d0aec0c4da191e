# Tests of the spbd executable as a user runs it.
add_executable(spbd_cli_tests cli_test.cpp)
target_compile_definitions(spbd_cli_tests PRIVATE SPBD_EXE="$<TARGET_FILE:spbd>" SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_cli_tests PRIVATE spbd_warnings GTest::gtest_main)
add_dependencies(spbd_cli_tests spbd)
gtest_discover_tests(spbd_cli_tests DISCOVERY_TIMEOUT 60)
