# The interpreter library (syntax, program, ...) and the spbd executable.
# Every .cpp of the library's parts, less the unit tests beside them.
set(SPBD_PARTS syntax program storage robot world)
set(SPBD_SOURCES)
foreach(part ${SPBD_PARTS})
  file(GLOB part_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*.cpp)
  list(FILTER part_sources EXCLUDE REGEX "_test\\.cpp$")
  list(APPEND SPBD_SOURCES ${part_sources})
endforeach()
add_library(spbd_interpreter STATIC ${SPBD_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/standard_predicates.cpp)
# stdlib/predicates.txt is built into the library, so that spbd needs no files at run time.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SPBD_STDLIB_DIR}/predicates.txt)
file(READ ${SPBD_STDLIB_DIR}/predicates.txt SPBD_PREDICATES_HEX HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," SPBD_PREDICATES_BYTES "${SPBD_PREDICATES_HEX}")
configure_file(program/standard_predicates.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/standard_predicates.cpp @ONLY)

target_include_directories(spbd_interpreter
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spbd_interpreter PRIVATE spbd_warnings ${OpenCV_LIBS})
target_include_directories(spbd_interpreter SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Unit tests sit beside the code they test: every *_test.cpp under interpreter/.
file(GLOB_RECURSE SPBD_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(spbd_unit_tests ${SPBD_UNIT_TESTS})
target_include_directories(spbd_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spbd_unit_tests PRIVATE spbd_interpreter spbd_warnings GTest::gtest_main)
gtest_discover_tests(spbd_unit_tests DISCOVERY_TIMEOUT 60)

# The spbd executable: argument parsing and one file per subcommand, over the library.
add_executable(spbd cli/main.cpp cli/check_command.cpp cli/fmt_command.cpp)
target_include_directories(spbd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spbd PRIVATE spbd_interpreter spbd_warnings CLI11::CLI11)
