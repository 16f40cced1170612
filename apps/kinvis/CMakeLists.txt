# The command-line program. Every command is one cmd_*.cpp registered in commands.cpp.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.2 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT KINVIS_BUILD_RENDER)
  list(FILTER app_sources EXCLUDE REGEX "/(render|gallery|play)_.*\\.cpp$|/cmd_(render|demo|view|bake|play|gallery)\\.cpp$")
endif()
# Everything but main() is a library: the fuzz targets (fuzz/) call the program's own parsers
# (presets, bake manifests, the study server) in process, and tests/cli checks the command line's
# settings against the library's setter.
set(app_lib_sources ${app_sources})
list(FILTER app_lib_sources EXCLUDE REGEX "/main\\.cpp$")
add_library(kinvis_app STATIC ${app_lib_sources})
target_link_libraries(kinvis_app PUBLIC kinvis_api kinvis_particles kinvis_look kinvis_io kinvis_data kinvis_study
  CLI11::CLI11 nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
target_include_directories(kinvis_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The program's own files parse options, call the library and write files; every loop that costs
# time is in the libraries, which keep -O3. At -O1 these files, most of them CLI11 and json
# templates, compile in a fraction of the time (docs/PERFORMANCE.md, "make demo").
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(kinvis_app PRIVATE -O1)
endif()
add_executable(kinvis ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(kinvis PRIVATE kinvis_app)
if(KINVIS_BUILD_RENDER)
  target_link_libraries(kinvis_app PUBLIC kinvis_render)
  target_compile_definitions(kinvis_app PUBLIC KINVIS_HAVE_RENDER=1)
endif()

# The study page (web/study) is compiled into the program; `kinvis study generate` writes it out.
set(study_web_dir ${PROJECT_SOURCE_DIR}/web/study)
set(study_web_files index.html study.js study.css)
list(TRANSFORM study_web_files PREPEND ${study_web_dir}/ OUTPUT_VARIABLE study_web_paths)
list(JOIN study_web_files ":" study_web_list)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/study_web_files.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/study_web_files.cpp -DSRC=${study_web_dir}
          -DFILES=${study_web_list} -P ${study_web_dir}/embed.cmake
  DEPENDS ${study_web_paths} ${study_web_dir}/embed.cmake VERBATIM)
target_sources(kinvis_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/study_web_files.cpp)
target_include_directories(kinvis_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The interactive viewer (kinvis view): a GLFW window and a Dear ImGui panel. Debian's
# libimgui-dev is a static library that already holds the GLFW and OpenGL3 backends.
if(KINVIS_BUILD_RENDER)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/*.cpp)
  target_sources(kinvis_app PRIVATE ${viewer_sources})
  target_link_libraries(kinvis_app PRIVATE PkgConfig::IMGUI glfw ${CMAKE_DL_LIBS})
endif()
