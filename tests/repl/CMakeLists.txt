# Golden transcripts of the REPL: each tests/repl/NAME.in is fed to `spbd repl --echo`
# in a fresh folder (with examples/ linked in); its output and exit status must be NAME.out.
add_executable(spbd_repl_transcript_tests transcript_test.cpp)
target_compile_definitions(spbd_repl_transcript_tests PRIVATE SPBD_EXE="$<TARGET_FILE:spbd>"
                                                             SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_repl_transcript_tests PRIVATE spbd_warnings GTest::gtest_main)
add_dependencies(spbd_repl_transcript_tests spbd)
gtest_discover_tests(spbd_repl_transcript_tests TEST_PREFIX "repl." DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# The REPL in a pseudo-terminal: completion, history, Ctrl-C.
add_executable(spbd_repl_terminal_tests terminal_test.cpp)
target_compile_definitions(spbd_repl_terminal_tests PRIVATE SPBD_EXE="$<TARGET_FILE:spbd>"
                                                           SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_repl_terminal_tests PRIVATE spbd_warnings GTest::gtest_main util)
add_dependencies(spbd_repl_terminal_tests spbd)
gtest_discover_tests(spbd_repl_terminal_tests TEST_PREFIX "repl." DISCOVERY_TIMEOUT 60)
