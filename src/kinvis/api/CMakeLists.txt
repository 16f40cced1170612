# The public API (kinvis/kinvis.hpp, docs/api.md): inputs, simulation setup, batch rendering.
# The command line, the Python package and the ParaView plugin call the library through it.
file(GLOB api_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT KINVIS_BUILD_RENDER)
  list(FILTER api_sources EXCLUDE REGEX "/(start_view|render_sequence|bake_job|bake_player|play_job)\\.cpp$")
endif()
find_package(nlohmann_json 3.2 CONFIG REQUIRED)  # the bake manifest
add_library(kinvis_api STATIC ${api_sources})
target_include_directories(kinvis_api PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(kinvis_api PUBLIC kinvis_particles kinvis_look kinvis_bake kinvis_io kinvis_data
  nlohmann_json::nlohmann_json)
if(KINVIS_BUILD_RENDER)
  target_link_libraries(kinvis_api PUBLIC kinvis_render kinvis_play)
  target_compile_definitions(kinvis_api PUBLIC KINVIS_HAVE_RENDER=1)
endif()
