# The installed package: an outside program builds against it (package_test.sh). Not in
# sanitizer builds: the installed library would want the sanitizers' runtime too.
if(NOT SPBD_SANITIZE)
  add_test(NAME embed.Package.AnOutsideProgramBuildsAgainstTheInstalledPackage
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(embed.Package.AnOutsideProgramBuildsAgainstTheInstalledPackage PROPERTIES TIMEOUT 120)
endif()
