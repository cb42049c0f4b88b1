# A solver team's project: it only knows the installed meshloom CMake package.
cmake_minimum_required(VERSION 3.18...3.31)
project(meshloom_consumer LANGUAGES CXX)
find_package(meshloom CONFIG REQUIRED)
# Every installed public header, each compiled on its own in one file: they are all installed and
# need nothing but the standard library and each other.
get_target_property(meshloom_include meshloom::meshloom INTERFACE_INCLUDE_DIRECTORIES)
list(GET meshloom_include 0 meshloom_include)
file(GLOB_RECURSE meshloom_headers RELATIVE "${meshloom_include}" "${meshloom_include}/meshloom/*.hpp")
list(LENGTH meshloom_headers meshloom_header_count)
if(meshloom_header_count LESS 20)
  message(FATAL_ERROR "only ${meshloom_header_count} meshloom headers installed under ${meshloom_include}")
endif()
set(all_headers "${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp")
file(WRITE "${all_headers}" "// Generated: one include per installed meshloom header.\n")
foreach(header IN LISTS meshloom_headers)
  file(APPEND "${all_headers}" "#include <${header}>\n")
endforeach()
add_executable(consumer main.cpp "${all_headers}")
target_link_libraries(consumer PRIVATE meshloom::meshloom)
# Run from the build tree without LD_LIBRARY_PATH.
set_target_properties(consumer PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:meshloom::meshloom>")
