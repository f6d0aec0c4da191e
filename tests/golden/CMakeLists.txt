# Golden tests: diagnostics (.task -> .diag), formatter (.input -> .golden), examples.
add_executable(spbd_golden_tests golden_test.cpp)
target_compile_definitions(spbd_golden_tests PRIVATE SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_golden_tests PRIVATE spbd_interpreter spbd_warnings GTest::gtest)
# PRE_TEST: a golden file added since the last build is still found.
gtest_discover_tests(spbd_golden_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
