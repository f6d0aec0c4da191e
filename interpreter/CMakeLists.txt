# The interpreter library (syntax, program, ...) and the spbd executable.
add_library(spbd_interpreter STATIC
  syntax/lexer.cpp
  syntax/token_check.cpp
  syntax/builder.cpp
  syntax/tree.cpp
  syntax/parser.cpp
  syntax/diagnostic.cpp
  syntax/views.cpp
  syntax/format.cpp
)
target_include_directories(spbd_interpreter
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spbd_interpreter PRIVATE spbd_warnings)

# Unit tests sit beside the code they test: every *_test.cpp under interpreter/.
file(GLOB_RECURSE SPBD_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(spbd_unit_tests ${SPBD_UNIT_TESTS})
target_include_directories(spbd_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spbd_unit_tests PRIVATE spbd_interpreter spbd_warnings GTest::gtest_main)
gtest_discover_tests(spbd_unit_tests DISCOVERY_TIMEOUT 60)
