# spbd: programming by demonstration for mobile robots.
cmake_minimum_required(VERSION 3.25)
project(spbd VERSION 0.1.0 DESCRIPTION "Programming by demonstration for mobile robots" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(SPBD_WERROR "Treat compiler warnings as errors" OFF)
option(SPBD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPBD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(SPBD_BENCH "Build the benchmarks" ON)
# The ROS 1 part (robot/ros/, world/ros/, session/ros/): AUTO builds it when Debian's ROS
# packages are there (./setup.sh installs them), ON insists, OFF leaves it out.
set(SPBD_ROS AUTO CACHE STRING "Build the ROS 1 backend: AUTO, ON or OFF")
set_property(CACHE SPBD_ROS PROPERTY STRINGS AUTO ON OFF)

add_library(spbd_warnings INTERFACE)
target_compile_options(spbd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                               -Wno-sign-conversion)
if(SPBD_WERROR)
  target_compile_options(spbd_warnings INTERFACE -Werror)
endif()
if(SPBD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# No multiply and add fused into one rounding where the compiler could fuse them (code
# built for AVX-512 has the instructions): the ray caster's vector walks give the scalar
# walk's ranges bit for bit by doing the same operations (interpreter/world/lanes.h).
add_compile_options(-ffp-contract=off)

# Programs load only the shared libraries they use (Debian's linker does not by default).
add_link_options(-Wl,--as-needed)

enable_testing()
find_package(GTest REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
# No imgcodecs: its ~140 shared libraries would be most of a simulation's memory; images
# are PNM (read by spbd) and PNG (libpng).
find_package(OpenCV REQUIRED COMPONENTS core imgproc aruco)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(Lua REQUIRED IMPORTED_TARGET lua5.4)
# cpp-httplib (the studio): Debian's libcpp-httplib-dev is a compiled library with a
# pkg-config file, whose Cflags name the TLS and compression options it was built with.
pkg_check_modules(httplib REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
# Debian's libompl-dev ships /usr/share/ompl/cmake/omplConfig.cmake (variables, no targets).
find_package(ompl CONFIG REQUIRED)
include(GoogleTest)
set(SPBD_WITH_ROS OFF)
if(NOT SPBD_ROS STREQUAL "OFF")
  include(cmake/ros1.cmake)
  if(SPBD_ROS_FOUND)
    set(SPBD_WITH_ROS ON)
  elseif(SPBD_ROS STREQUAL "ON")
    message(FATAL_ERROR "SPBD_ROS=ON, but ROS 1 is not complete here (missing: ${SPBD_ROS_MISSING}); "
                        "./setup.sh installs Debian's ROS packages")
  else()
    message(STATUS "spbd: without the ROS backend (missing: ${SPBD_ROS_MISSING})")
  endif()
endif()

add_subdirectory(stdlib)
include(GNUInstallDirs)
add_subdirectory(interpreter)
add_subdirectory(bindings)
add_subdirectory(tests)
if(SPBD_BENCH)
  add_subdirectory(bench)
endif()
