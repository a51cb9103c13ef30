find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per area folder under unit/ and integration/, so an area's tests build and
# run on their own (`ctest -R unit_fit`).
foreach(kind unit integration)
  file(GLOB area_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/*)
  foreach(dir ${area_dirs})
    if(IS_DIRECTORY ${dir})
      get_filename_component(area ${dir} NAME)
      file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
      if(sources)
        set(target test_${kind}_${area})
        add_executable(${target} ${sources})
        target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
        target_link_libraries(${target} PRIVATE legtune::legtune PkgConfig::MATIO GTest::gtest GTest::gtest_main legtune_warnings)
        target_compile_definitions(${target} PRIVATE
          LEGTUNE_CLI_PATH="$<TARGET_FILE:legtune_cli>"
          LEGTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
        add_dependencies(${target} legtune_cli)
        if(area STREQUAL "abi")  # the leg's shared library, through its C header
          target_link_libraries(${target} PRIVATE legtune_controller)
        endif()
        if(area STREQUAL "sim")  # the virtual leg (MuJoCo + the leg's library)
          target_link_libraries(${target} PRIVATE legtune_sim)
        endif()
        if(area STREQUAL "server")
          find_package(ZLIB REQUIRED)  # compressed request bodies in limits_test
          target_link_libraries(${target} PRIVATE legtune_server ZLIB::ZLIB)
        endif()
        add_test(NAME ${kind}_${area} COMMAND ${target})
      endif()
    endif()
  endforeach()
endforeach()
add_subdirectory(e2e)

# The page's logic that needs no browser (tests/js), under node's own test runner.
find_program(LEGTUNE_NODE node)
if(LEGTUNE_NODE)
  add_test(NAME js_unit COMMAND ${LEGTUNE_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/js/)
endif()

# The include rule of docs/ARCHITECTURE.md: no area includes a higher one.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME lint_include_graph
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-includes ${PROJECT_SOURCE_DIR})

# The function-size rule of docs/ARCHITECTURE.md on the C++ (Universal Ctags gives each
# definition's extent); the page's JavaScript is held by tests/js/function-size.test.mjs.
add_test(NAME lint_function_size
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-function-size ${PROJECT_SOURCE_DIR})
