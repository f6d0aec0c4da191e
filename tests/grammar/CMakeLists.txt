# The grammar agreement test: grammar/spbd.ebnf read, checked and sampled against the parser.
add_executable(spbd_grammar_test grammar_test.cpp)
target_link_libraries(spbd_grammar_test PRIVATE spbd_interpreter spbd_warnings GTest::gtest_main)
target_compile_definitions(spbd_grammar_test
  PRIVATE SPBD_GRAMMAR_FILE="${PROJECT_SOURCE_DIR}/grammar/spbd.ebnf")
gtest_discover_tests(spbd_grammar_test DISCOVERY_TIMEOUT 60)
