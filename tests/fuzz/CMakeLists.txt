# libFuzzer harnesses (clang; LEGTUNE_BUILD_FUZZ=ON, which also turns on ASan + UBSan). One program
# per parser of untrusted input. ctest runs each for a few seconds on its seed corpus
# (tests/fuzz/corpus/<harness>/); scripts/fuzz runs them longer. New inputs the fuzzer finds go to
# a scratch folder in the build tree, never into the seed corpus.
set(LEGTUNE_FUZZ_SECONDS 8 CACHE STRING "seconds each harness runs under ctest (8 harnesses: about a minute in all)")
# Without LEGTUNE_BUILD_FUZZ (the README's `./test`, GCC) each harness is built with
# replay_main.cpp instead and replays its seed corpus once (ctest fuzz_replay_<harness>): every
# harness compiles against today's APIs in both builds, not only in the sanitized one.
set(LEGTUNE_FUZZ_HARNESSES profile model_file device_settings manifest package csv mat api_body)
foreach(name ${LEGTUNE_FUZZ_HARNESSES})
  set(target fuzz_${name})
  if(LEGTUNE_BUILD_FUZZ)
    add_executable(${target} ${target}.cpp)
  else()
    add_executable(${target} ${target}.cpp replay_main.cpp)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE legtune::legtune PkgConfig::MATIO legtune_warnings)
  if(name STREQUAL "api_body")  # the service's request readers
    target_link_libraries(${target} PRIVATE legtune_server)
  endif()
  target_compile_definitions(${target} PRIVATE LEGTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT LEGTUNE_BUILD_FUZZ)
    add_test(NAME fuzz_replay_${name}
             COMMAND $<TARGET_FILE:${target}> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz_replay)
    continue()
  endif()
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
  file(MAKE_DIRECTORY ${scratch})
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   $<TARGET_FILE:${target}> -max_total_time=${LEGTUNE_FUZZ_SECONDS}
                   -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${name}-
                   ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz)
endforeach()
