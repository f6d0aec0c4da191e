# Fuzz targets of the syntax module: the libFuzzer binary (SPBD_FUZZ=ON, clang) and,
# always, the same target run over the seed corpus as a CTest test.

# spbd_fuzz_corpus: the fuzz target fed every file of the corpus by a small driver.
add_executable(spbd_fuzz_corpus fuzz_parse.cpp run_corpus.cpp)
target_link_libraries(spbd_fuzz_corpus PRIVATE spbd_interpreter spbd_warnings)
add_test(NAME fuzz_corpus COMMAND spbd_fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

if(SPBD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SPBD_FUZZ needs clang: configure with CC=clang CXX=clang++")
  endif()
  # The library is instrumented for coverage and checked by ASan and UBSan, so that
  # libFuzzer sees inside the parser; whatever links it gets the sanitizer runtimes.
  set(SPBD_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
                           -fno-omit-frame-pointer)
  target_compile_options(spbd_interpreter PRIVATE -fsanitize=fuzzer-no-link ${SPBD_FUZZ_SANITIZERS})
  target_link_options(spbd_interpreter INTERFACE -fsanitize=address,undefined)
  target_compile_options(spbd_fuzz_corpus PRIVATE ${SPBD_FUZZ_SANITIZERS})

  add_executable(spbd_fuzz_parse fuzz_parse.cpp)
  target_compile_options(spbd_fuzz_parse PRIVATE -fsanitize=fuzzer ${SPBD_FUZZ_SANITIZERS})
  target_link_options(spbd_fuzz_parse PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(spbd_fuzz_parse PRIVATE spbd_interpreter spbd_warnings)
endif()
