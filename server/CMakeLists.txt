# legtune_server: the tuning interface's HTTP service (a shell over the library) with the page's
# files embedded at build time. cpp-httplib: Debian builds it as a shared library (the header
# declares, libcpp-httplib.so implements; its Cflags select the TLS/zlib/brotli ABI), so it is
# linked through pkg-config, not used header-only.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

set(web_dir ${PROJECT_SOURCE_DIR}/web)
set(vendor_files
  ${web_dir}/node_modules/uplot/dist/uPlot.iife.min.js
  ${web_dir}/node_modules/uplot/dist/uPlot.min.css
  ${web_dir}/node_modules/marked/lib/marked.umd.js)
foreach(f ${vendor_files})
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "${f} is missing: the page's npm packages are not installed. Run "
                        "`cd web && npm ci` (scripts/install-deps does it when node_modules is missing).")
  endif()
endforeach()

file(GLOB_RECURSE app_files CONFIGURE_DEPENDS ${web_dir}/app/*)
file(GLOB screenshot_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/screenshots/*.png)
# A literal glob: re-checked at build time, so the guide is picked up when it appears.
file(GLOB guide CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/clinician-guide.md)
set(manifest "")
foreach(f ${app_files})
  file(RELATIVE_PATH rel ${web_dir}/app ${f})
  string(APPEND manifest "/${rel}|${f}\n")
endforeach()
# Appends "<url_dir><file name>|<file>" to the manifest for each file.
function(append_by_name url_dir)
  foreach(f ${ARGN})
    get_filename_component(name ${f} NAME)
    string(APPEND manifest "${url_dir}${name}|${f}\n")
  endforeach()
  set(manifest "${manifest}" PARENT_SCOPE)
endfunction()
append_by_name(/vendor/ ${vendor_files})
if(guide)
  string(APPEND manifest "/help/clinician-guide.md|${guide}\n")
endif()
append_by_name(/help/screenshots/ ${screenshot_files})
set(manifest_file ${CMAKE_CURRENT_BINARY_DIR}/embed_manifest.txt)
file(CONFIGURE OUTPUT ${manifest_file} CONTENT "${manifest}")
set(embedded_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_web.cpp)
add_custom_command(
  OUTPUT ${embedded_cpp}
  COMMAND ${CMAKE_COMMAND} -DMANIFEST=${manifest_file} -DOUTPUT=${embedded_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${manifest_file} ${app_files} ${vendor_files} ${screenshot_files}
          ${guide} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the web files into the server"
  VERBATIM)

# Three layers (docs/ARCHITECTURE.md): http/ (the listener and request handling), clinic/ (records,
# sessions and the service that owns the clinic's logic), routes/ (thin handlers).
file(GLOB server_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/http/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/clinic/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/routes/*.cpp)
add_library(legtune_server STATIC ${server_sources} ${embedded_cpp})
target_include_directories(legtune_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(legtune_server
  PUBLIC legtune::legtune PkgConfig::HTTPLIB SQLite::SQLite3 Threads::Threads
  PRIVATE legtune_sim legtune_warnings)
target_compile_definitions(legtune_server PRIVATE LEGTUNE_VERSION="${PROJECT_VERSION}")
