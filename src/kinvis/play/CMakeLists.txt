# Playback of bakes on the GPU (DESIGN.md: Bake ──► Player ──► Renderer): the layer that knows both
# the bake's formats and OpenGL, so that the renderer needs nothing of the bake.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
file(GLOB play_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(kinvis_play STATIC ${play_sources})
target_include_directories(kinvis_play PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(kinvis_play PUBLIC kinvis_render kinvis_bake PkgConfig::EPOXY)
