# Language tests (golden), grammar agreement, fuzz corpus and bad-input tests.
foreach(dir golden grammar cli fuzz runs repl demo edits embed studio ros)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
