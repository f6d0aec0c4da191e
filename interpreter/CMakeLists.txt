# The interpreter library (syntax, program, ...) and the spbd executable.
# Every .cpp of the library's parts, less the unit tests beside them.
set(SPBD_PARTS syntax program storage robot world perception control runtime demo session repl studio)
set(SPBD_SOURCES)
foreach(part ${SPBD_PARTS})
  file(GLOB part_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*.cpp)
  list(FILTER part_sources EXCLUDE REGEX "_test\\.cpp$")
  list(APPEND SPBD_SOURCES ${part_sources})
endforeach()
# The ROS part: in folders of their own (ros/), which the glob above does not reach.
if(SPBD_WITH_ROS)
  file(GLOB SPBD_ROS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/robot/ros/*.cpp
                                               ${CMAKE_CURRENT_SOURCE_DIR}/world/ros/*.cpp
                                               ${CMAKE_CURRENT_SOURCE_DIR}/session/ros/*.cpp)
  list(FILTER SPBD_ROS_SOURCES EXCLUDE REGEX "_test\\.cpp$")
  list(APPEND SPBD_SOURCES ${SPBD_ROS_SOURCES})
endif()
add_library(spbd_interpreter STATIC ${SPBD_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/standard_predicates.cpp
                                     ${CMAKE_CURRENT_BINARY_DIR}/standard_models.cpp
                                     ${CMAKE_CURRENT_BINARY_DIR}/editor_files.cpp)
# stdlib/predicates.txt is built into the library, so that spbd needs no files at run time.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SPBD_STDLIB_DIR}/predicates.txt)
file(READ ${SPBD_STDLIB_DIR}/predicates.txt SPBD_PREDICATES_HEX HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," SPBD_PREDICATES_BYTES "${SPBD_PREDICATES_HEX}")
configure_file(program/standard_predicates.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/standard_predicates.cpp @ONLY)
# The standard predicate models (stdlib/models/*.lua) too, regenerated when one changes.
file(GLOB SPBD_MODEL_FILES CONFIGURE_DEPENDS ${SPBD_STDLIB_DIR}/models/*.lua)
list(SORT SPBD_MODEL_FILES)
string(REPLACE ";" "|" SPBD_MODEL_FILE_LIST "${SPBD_MODEL_FILES}")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/standard_models.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/standard_models.cpp -DBASE=${SPBD_STDLIB_DIR}
          -DHEADER=perception/standard_models.h -DNAMESPACE=spbd::perception -DFUNCTION=standard_models
          "-DFILES=${SPBD_MODEL_FILE_LIST}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${SPBD_MODEL_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding stdlib/models/*.lua" VERBATIM)

# The studio's page (editor/*.html, *.js, *.css), built in the same way.
file(GLOB SPBD_EDITOR_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/editor/*.html ${PROJECT_SOURCE_DIR}/editor/*.js
                                              ${PROJECT_SOURCE_DIR}/editor/*.css)
list(SORT SPBD_EDITOR_FILES)
string(REPLACE ";" "|" SPBD_EDITOR_FILE_LIST "${SPBD_EDITOR_FILES}")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/editor_files.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/editor_files.cpp -DBASE=${PROJECT_SOURCE_DIR}/editor
          -DHEADER=studio/editor_files.h -DNAMESPACE=spbd::studio -DFUNCTION=editor_files
          "-DFILES=${SPBD_EDITOR_FILE_LIST}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${SPBD_EDITOR_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding editor/" VERBATIM)

# OMPL (control/ only, never in a public header) as one target. Its include list names
# /usr/include itself, which as a system directory would break #include_next in the C++
# library's headers, so that one is left out.
set(SPBD_OMPL_INCLUDE_DIRS ${OMPL_INCLUDE_DIRS})
list(REMOVE_ITEM SPBD_OMPL_INCLUDE_DIRS /usr/include)
add_library(spbd_ompl INTERFACE)
target_include_directories(spbd_ompl SYSTEM INTERFACE ${SPBD_OMPL_INCLUDE_DIRS})
target_link_libraries(spbd_ompl INTERFACE ${OMPL_LIBRARIES})

target_include_directories(spbd_interpreter
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The build's own helper targets stay out of the installed package, which names OMPL
# through a target of its own (cmake/spbdConfig.cmake.in).
target_link_libraries(spbd_interpreter PRIVATE $<BUILD_INTERFACE:spbd_warnings> ${OpenCV_LIBS} PNG::PNG PkgConfig::Lua
                                               $<BUILD_INTERFACE:spbd_ompl> nlohmann_json::nlohmann_json
                                               PkgConfig::httplib)
target_link_libraries(spbd_interpreter INTERFACE $<INSTALL_INTERFACE:spbd::ompl>)
target_include_directories(spbd_interpreter SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
if(SPBD_WITH_ROS)
  target_include_directories(spbd_interpreter SYSTEM PRIVATE ${SPBD_ROS_INCLUDE_DIRS})
  target_link_libraries(spbd_interpreter PRIVATE ${SPBD_ROS_LIBRARIES})
  target_compile_definitions(spbd_interpreter PRIVATE SPBD_WITH_ROS=1)
  add_dependencies(spbd_interpreter spbd_msgs_generated)
endif()

# Unit tests sit beside the code they test: every *_test.cpp of a part builds into that
# part's test program (spbd_syntax_tests, ...), so that a part's tests load only the
# libraries it needs (OpenCV alone takes a quarter of a second to load).
foreach(part ${SPBD_PARTS})
  file(GLOB part_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*_test.cpp)
  if(part_tests)
    add_executable(spbd_${part}_tests ${part_tests})
    target_include_directories(spbd_${part}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(spbd_${part}_tests PRIVATE SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_include_directories(spbd_${part}_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(spbd_${part}_tests PRIVATE spbd_interpreter spbd_warnings GTest::gtest_main ${OpenCV_LIBS}
                                                     PkgConfig::Lua)
    if(part STREQUAL "control")
      target_link_libraries(spbd_${part}_tests PRIVATE spbd_ompl)  # a test pins OMPL's seeding
    endif()
    if(part STREQUAL "studio")  # its tests are httplib clients of a studio, and start spbd itself
      target_link_libraries(spbd_${part}_tests PRIVATE PkgConfig::httplib nlohmann_json::nlohmann_json)
      target_compile_definitions(spbd_${part}_tests PRIVATE SPBD_BINARY="$<TARGET_FILE:spbd>")
      add_dependencies(spbd_${part}_tests spbd)
    endif()
    # Names start with the part's ("perception.LuaSandboxBudget..."): ctest -R perception.
    gtest_discover_tests(spbd_${part}_tests TEST_PREFIX "${part}." DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The spbd executable: argument parsing and one file per subcommand, over the library.
add_executable(spbd cli/main.cpp cli/check_command.cpp cli/fmt_command.cpp cli/sim_command.cpp cli/run_command.cpp
                    cli/repl_command.cpp cli/demo_command.cpp cli/robot_choice.cpp cli/signals.cpp cli/edit_command.cpp
                    cli/studio_command.cpp cli/ros_command.cpp)
target_include_directories(spbd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spbd PRIVATE spbd_interpreter spbd_warnings CLI11::CLI11)
# The REPL's world when none is given: the example hall of the source tree.
target_compile_definitions(spbd PRIVATE SPBD_EXAMPLE_WORLD="${PROJECT_SOURCE_DIR}/examples/worlds/patrol.world")

# The installed package (DESIGN.md section 7): the library as spbd::spbd with its public
# headers, the spbd program, and find_package(spbd) files. tests/embed builds an
# outside program against it.
include(CMakePackageConfigHelpers)
set_target_properties(spbd_interpreter PROPERTIES EXPORT_NAME spbd OUTPUT_NAME spbd)
install(TARGETS spbd_interpreter EXPORT spbdTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS spbd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/spbd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(SPBD_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/spbd)
install(EXPORT spbdTargets NAMESPACE spbd:: DESTINATION ${SPBD_PACKAGE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/spbdConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/spbdConfig.cmake INSTALL_DESTINATION ${SPBD_PACKAGE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/spbdConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/spbdConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/spbdConfigVersion.cmake
        DESTINATION ${SPBD_PACKAGE_DIR})
