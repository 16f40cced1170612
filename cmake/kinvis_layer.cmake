# kinvis_add_layer(NAME DEPS ...) makes the static library kinvis_NAME from every .cpp in
# src/kinvis/NAME. Adding a source file needs no CMake edit (STYLE.md points 2 and 3).
function(kinvis_add_layer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/kinvis/${name}/*.cpp
       ${PROJECT_SOURCE_DIR}/src/kinvis/${name}/*/*.cpp)
  if(NOT sources)
    add_library(kinvis_${name} INTERFACE)
    target_include_directories(kinvis_${name} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(kinvis_${name} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(kinvis_${name} STATIC ${sources})
  target_include_directories(kinvis_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(kinvis_${name} PUBLIC ${ARG_DEPS})
endfunction()
