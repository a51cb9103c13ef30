cmake_minimum_required(VERSION 3.25)
project(legtune VERSION 0.1.0 LANGUAGES C CXX)

option(LEGTUNE_BUILD_TESTS "Build the unit and integration tests" ON)
option(LEGTUNE_BUILD_BENCH "Build the Google Benchmark programs" ON)

option(LEGTUNE_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(LEGTUNE_BUILD_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang; implies LEGTUNE_SANITIZE)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Sanitizers for the whole tree (tests included): any report aborts the program, so a test that
# triggers one fails. With LEGTUNE_BUILD_FUZZ every library also gets libFuzzer's coverage
# instrumentation; only the harnesses link the fuzzer's main.
if(LEGTUNE_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LEGTUNE_BUILD_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  set(LEGTUNE_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(LEGTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ccache, when the machine has it, makes rebuilds in several checkouts cheap.
find_program(LEGTUNE_CCACHE ccache)
if(LEGTUNE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${LEGTUNE_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${LEGTUNE_CCACHE})
endif()

add_library(legtune_warnings INTERFACE)
target_compile_options(legtune_warnings INTERFACE -Wall -Wextra -Wpedantic)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(ZLIB REQUIRED)

# core: units, phase grid, errors, atomic files. No third-party dependencies.
file(GLOB_RECURSE LEGTUNE_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(legtune_core STATIC ${LEGTUNE_CORE_SOURCES})
target_include_directories(legtune_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(legtune_core PRIVATE legtune_warnings)

# control: the real-time controller. Depends on core only (the build enforces the rule).
file(GLOB_RECURSE LEGTUNE_CONTROL_SOURCES CONFIGURE_DEPENDS src/control/*.cpp)
if(LEGTUNE_CONTROL_SOURCES)
  add_library(legtune_control STATIC ${LEGTUNE_CONTROL_SOURCES})
  target_link_libraries(legtune_control PUBLIC legtune_core PRIVATE legtune_warnings)
else()
  add_library(legtune_control INTERFACE)
  target_link_libraries(legtune_control INTERFACE legtune_core)
endif()

# legtune_package: the leg's boundary (src/package): the controller package (model.bin +
# manifest.json), device settings files and the checked JSON reader they use: control +
# nlohmann-json (header-only) and nothing else, so the leg's shared library can check a package's
# manifest without Eigen, fmt or matio (scripts/check-includes keeps tuning out of the folder).
# The built-in device settings, generated from devices/open_source_leg.json, are the legtune
# library's: the leg never needs them.
set(LEGTUNE_PACKAGE_SOURCES
  src/package/controller_package.cpp src/package/device_settings_file.cpp src/package/json_input.cpp)
add_library(legtune_package STATIC ${LEGTUNE_PACKAGE_SOURCES})
target_link_libraries(legtune_package PUBLIC legtune_control nlohmann_json::nlohmann_json
  PRIVATE legtune_warnings)

# legtune: everything else (data, analysis, fit, tuning, io, assess, the built-in device settings).
file(GLOB_RECURSE LEGTUNE_SOURCES CONFIGURE_DEPENDS
  src/data/*.cpp src/plot/*.cpp src/analysis/*.cpp src/qp/*.cpp src/fit/*.cpp src/tuning/*.cpp src/io/*.cpp src/assess/*.cpp
  src/package/*.cpp)
list(TRANSFORM LEGTUNE_PACKAGE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM LEGTUNE_SOURCES ${LEGTUNE_PACKAGE_SOURCES})
# The Open-Source Leg's device settings (devices/open_source_leg.json), built into the library:
# package/builtin_device_settings.hpp.
set(LEGTUNE_OSL_SETTINGS_FILE ${CMAKE_CURRENT_SOURCE_DIR}/devices/open_source_leg.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LEGTUNE_OSL_SETTINGS_FILE})
file(READ ${LEGTUNE_OSL_SETTINGS_FILE} LEGTUNE_OSL_SETTINGS_JSON)
configure_file(cmake/builtin_device_settings.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_device_settings.cpp @ONLY)
add_library(legtune STATIC ${LEGTUNE_SOURCES}
            ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_device_settings.cpp)
add_library(legtune::legtune ALIAS legtune)
target_link_libraries(legtune
  PUBLIC legtune_core legtune_control legtune_package Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Boost::headers
  PRIVATE PkgConfig::MATIO ZLIB::ZLIB legtune_warnings)

# legtune_sim: the virtual leg (src/sim): MuJoCo physics of the prosthesis running the exported
# package through the leg's own shared library (abi/). Nothing else in the library, and neither
# the leg's library nor control, links it.
find_package(mujoco REQUIRED)
# Debian's mujoco config lists /usr/include/libqhull_r/ among its include directories, which only
# libqhull-dev provides and which the physics headers never include: keep the directories that exist.
get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(mujoco_existing_includes "")
foreach(dir IN LISTS mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND mujoco_existing_includes "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing_includes}")
file(GLOB_RECURSE LEGTUNE_SIM_SOURCES CONFIGURE_DEPENDS src/sim/*.cpp)
set(LEGTUNE_OSL_DEVICE_FILE ${CMAKE_CURRENT_SOURCE_DIR}/devices/open_source_leg.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LEGTUNE_OSL_DEVICE_FILE})
file(READ ${LEGTUNE_OSL_DEVICE_FILE} LEGTUNE_OSL_MJCF)
configure_file(cmake/builtin_device.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_device.cpp
               @ONLY)
add_library(legtune_sim STATIC ${LEGTUNE_SIM_SOURCES}
            ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_device.cpp)
target_include_directories(legtune_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/sim)
target_link_libraries(legtune_sim PUBLIC legtune::legtune
  PRIVATE mujoco::mujoco legtune_controller legtune_warnings)

# legtune_server: the tuning interface's HTTP service with the page embedded (server/).
add_subdirectory(server)

file(GLOB LEGTUNE_APP_SOURCES CONFIGURE_DEPENDS apps/legtune/*.cpp)
add_executable(legtune_cli ${LEGTUNE_APP_SOURCES})
set_target_properties(legtune_cli PROPERTIES OUTPUT_NAME legtune)
target_link_libraries(legtune_cli PRIVATE legtune::legtune legtune_sim legtune_server CLI11::CLI11 legtune_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/abi/CMakeLists.txt)
  add_subdirectory(abi)
endif()

if(LEGTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(examples)
if(LEGTUNE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(LEGTUNE_BUILD_FUZZ OR LEGTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/fuzz)  # fuzzed when LEGTUNE_BUILD_FUZZ, else each replays its corpus
endif()
