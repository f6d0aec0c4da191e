# The Lua module: spbd.so, for `require "spbd"` (lua5.4 finds it on package.cpath).
# The library goes into a shared object, so its code is built position-independent.
set_target_properties(spbd_interpreter PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(spbd_lua MODULE lua_module.cpp)
set_target_properties(spbd_lua PROPERTIES OUTPUT_NAME spbd PREFIX "")
target_link_libraries(spbd_lua PRIVATE spbd_interpreter spbd_warnings PkgConfig::Lua)
install(TARGETS spbd_lua LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/lua/5.4)

# The module's tests: Lua scripts run by Debian's lua5.4 (not in sanitizer builds: the
# interpreter is not built with the sanitizers' runtime).
find_program(SPBD_LUA_INTERPRETER NAMES lua5.4)
if(SPBD_LUA_INTERPRETER AND NOT SPBD_SANITIZE)
  add_test(NAME bindings.Lua.TheModuleDrivesASession
           COMMAND ${SPBD_LUA_INTERPRETER} ${CMAKE_CURRENT_SOURCE_DIR}/module_test.lua ${PROJECT_SOURCE_DIR})
  set_tests_properties(bindings.Lua.TheModuleDrivesASession PROPERTIES
                       ENVIRONMENT "LUA_CPATH=$<TARGET_FILE_DIR:spbd_lua>/?.so" TIMEOUT 60)
endif()
