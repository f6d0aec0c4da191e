# Golden tests of `spbd edit`: each tests/edits/NAME.cmd is run on copies of the fixtures.
add_executable(spbd_edits_tests edits_test.cpp)
target_compile_definitions(spbd_edits_tests PRIVATE SPBD_EXE="$<TARGET_FILE:spbd>" SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_edits_tests PRIVATE spbd_warnings GTest::gtest_main)
add_dependencies(spbd_edits_tests spbd)
gtest_discover_tests(spbd_edits_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
