# An outside program built against the installed spbd package, as a user's would be.
cmake_minimum_required(VERSION 3.25)
project(spbd_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(spbd 0.1 REQUIRED)
add_executable(patrol_once main.cpp)
target_link_libraries(patrol_once PRIVATE spbd::spbd)
