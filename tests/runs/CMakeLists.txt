# Golden traces of playback: `spbd run` on the paper's experiments (tests/runs/*.args).
add_executable(spbd_runs_tests runs_test.cpp)
target_compile_definitions(spbd_runs_tests PRIVATE SPBD_EXE="$<TARGET_FILE:spbd>" SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_runs_tests PRIVATE spbd_warnings GTest::gtest_main)
add_dependencies(spbd_runs_tests spbd)
gtest_discover_tests(spbd_runs_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# The examples in changed copies of the example hall (changed_worlds.h), asserting outcomes.
add_executable(spbd_changed_world_tests changed_world_test.cpp)
target_compile_definitions(spbd_changed_world_tests PRIVATE SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_changed_world_tests PRIVATE spbd_interpreter spbd_warnings GTest::gtest_main)
gtest_discover_tests(spbd_changed_world_tests DISCOVERY_TIMEOUT 60)
