# Benchmarks: the .task front end (parse, format, tree memory) and the simulator.
find_package(benchmark REQUIRED)

add_executable(spbd_bench_syntax syntax_bench.cpp)
target_link_libraries(spbd_bench_syntax PRIVATE benchmark::benchmark spbd_interpreter spbd_warnings)
# BM_Lex times the lexer as parse() runs it, through the library's internal header.
target_include_directories(spbd_bench_syntax PRIVATE ${PROJECT_SOURCE_DIR}/interpreter)

# The simulator: one and a hundred Pioneers in Stage's cave (../shared/stage-worlds).
add_executable(spbd_bench_sim sim_bench.cpp)
target_compile_definitions(spbd_bench_sim PRIVATE SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_bench_sim PRIVATE benchmark::benchmark spbd_interpreter spbd_warnings)

# Planning (control/) in the example hall, whose maps come from control's test helpers,
# and across the cave of Stage's simple.world (../shared/stage-worlds).
add_executable(spbd_bench_control control_bench.cpp)
target_compile_definitions(spbd_bench_control PRIVATE SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(spbd_bench_control PRIVATE ${PROJECT_SOURCE_DIR}/interpreter)
target_link_libraries(spbd_bench_control PRIVATE benchmark::benchmark spbd_interpreter spbd_warnings)

# Perception: every standard predicate on one frame, natively and through Lua; creating it.
add_executable(spbd_bench_perception perception_bench.cpp)
target_link_libraries(spbd_bench_perception PRIVATE benchmark::benchmark spbd_interpreter spbd_warnings)

# Playback: brave patrolling for 300 s of robot time, with sensing and planning.
add_executable(spbd_bench_playback playback_bench.cpp)
target_compile_definitions(spbd_bench_playback PRIVATE SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_bench_playback PRIVATE benchmark::benchmark spbd_interpreter spbd_warnings)

# The REPL: opening a session on the example hall, and the commands that do not advance
# robot time (targets, issue 7: start within 300 ms, the prompt back within 50 ms).
add_executable(spbd_bench_repl repl_bench.cpp)
target_compile_definitions(spbd_bench_repl PRIVATE SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_bench_repl PRIVATE benchmark::benchmark spbd_interpreter spbd_warnings)

# The studio: a tap to the robot's first command, a text edit of 1,000 lines to the new
# state, over its HTTP API on this machine (targets, issue 8: 50 ms and 100 ms).
add_executable(spbd_bench_studio studio_bench.cpp)
target_compile_definitions(spbd_bench_studio PRIVATE SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spbd_bench_studio PRIVATE benchmark::benchmark spbd_interpreter spbd_warnings PkgConfig::httplib
                                                nlohmann_json::nlohmann_json)

# The ROS backend through a real master: round trip, the server's pace, RosRobot's cost per tick.
if(SPBD_WITH_ROS)
  add_executable(spbd_bench_ros ros_bench.cpp)
  target_compile_definitions(spbd_bench_ros PRIVATE SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPBD_EXE="$<TARGET_FILE:spbd>")
  target_link_libraries(spbd_bench_ros PRIVATE spbd_interpreter spbd_warnings)
  add_dependencies(spbd_bench_ros spbd)
endif()

# Navigation where the robot fits (issue 21): gotos in Stage's UoA lab and hospital,
# planned and followed on the simulator, against the exhaustive lattice search.
add_executable(spbd_bench_navigation navigation_bench.cpp)
target_compile_definitions(spbd_bench_navigation PRIVATE SPBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(spbd_bench_navigation PRIVATE ${PROJECT_SOURCE_DIR}/interpreter)
target_link_libraries(spbd_bench_navigation PRIVATE spbd_interpreter spbd_warnings)
