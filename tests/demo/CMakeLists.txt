# Golden demonstrations: `spbd demo record` in the example hall, `spbd demo compile`,
# then the compiled task checked, formatted and played back (tests/demo/*.args).
add_executable(spbd_demo_golden_tests demo_golden_test.cpp)
target_compile_definitions(spbd_demo_golden_tests PRIVATE SPBD_EXE="$<TARGET_FILE:spbd>" SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_demo_golden_tests PRIVATE spbd_warnings GTest::gtest_main)
add_dependencies(spbd_demo_golden_tests spbd)
gtest_discover_tests(spbd_demo_golden_tests TEST_PREFIX "demo." DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# The two commands as a user runs them: exit statuses, messages, files kept or refused.
add_executable(spbd_demo_cli_tests demo_cli_test.cpp)
target_compile_definitions(spbd_demo_cli_tests PRIVATE SPBD_EXE="$<TARGET_FILE:spbd>" SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_demo_cli_tests PRIVATE spbd_warnings GTest::gtest_main)
add_dependencies(spbd_demo_cli_tests spbd)
gtest_discover_tests(spbd_demo_cli_tests TEST_PREFIX "demo." DISCOVERY_TIMEOUT 60)

# The acceptance sessions of the paper's three experiments (acceptance/*.session): record,
# compile, edit, then play back in the hall and in changed copies of it (tests/support/changed_worlds.h).
add_executable(spbd_acceptance_tests acceptance/acceptance_test.cpp)
target_compile_definitions(spbd_acceptance_tests PRIVATE SPBD_EXE="$<TARGET_FILE:spbd>" SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_acceptance_tests PRIVATE spbd_interpreter spbd_warnings GTest::gtest_main)
add_dependencies(spbd_acceptance_tests spbd)
gtest_discover_tests(spbd_acceptance_tests TEST_PREFIX "demo." DISCOVERY_TIMEOUT 60)
