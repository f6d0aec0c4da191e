# Browser tests of `spbd studio`: node's test runner drives Debian's Chromium through
# playwright-core (tests/studio/node_modules, from `npm ci`; ./setup.sh test installs it).
# Only in the normal build: under the sanitizers they would test Chromium's build, not ours.
if(SPBD_SANITIZE)
  return()
endif()
find_program(SPBD_NODE node)
if(NOT SPBD_NODE OR NOT EXISTS /usr/bin/chromium)
  message(STATUS "studio browser tests: off (they need node and /usr/bin/chromium; ./setup.sh test installs them)")
  return()
endif()
# name -> file
set(SPBD_BROWSER_TESTS TextToGraphicsToText=text_round_trip TwoPagesStayConsistent=two_pages TapToDrive=tap_to_drive
                       DemonstrateByTapping=demonstrate DragAWaypoint=drag_waypoint
                       BendThePath=bend_path
                       CaptureIntentions=capture BreakOnABlock=capture_block
                       TeachNaiveTracking=teach_naive_tracking ComposeTasks=compose RestoreByTouch=restore_by_touch
                       HoldToDrive=hold_to_drive CarryAndReplay=carry_and_replay
                       LogAndSpeed=log_and_speed SmallScreen=small_screen OpenNewSaveAs=files
                       TheTaskAsAPicture=structure ASentenceFromAUsersOwnModel=own_sentence
                       DrawTheFourByTouch=draw_four)
foreach(entry ${SPBD_BROWSER_TESTS})
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 name)
  list(GET pair 1 file)
  add_test(NAME studio.Browser.${name}
           COMMAND ${SPBD_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/${file}.test.mjs
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(studio.Browser.${name} PROPERTIES
    ENVIRONMENT "SPBD_BINARY=$<TARGET_FILE:spbd>;SPBD_STUDIO_ARTEFACTS=${CMAKE_CURRENT_BINARY_DIR}"
    TIMEOUT 90
    RESOURCE_LOCK chromium)  # one browser at a time: two would slow each other on two cores
endforeach()
