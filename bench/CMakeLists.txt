# Google Benchmark programs: one executable per bench/*_bench.cpp.
find_package(benchmark CONFIG REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE kinvis_particles kinvis_data kinvis_io kinvis_bake benchmark::benchmark)
  if(KINVIS_BUILD_RENDER AND TARGET kinvis_render)
    target_link_libraries(${name} PRIVATE kinvis_render)
    target_compile_definitions(${name} PRIVATE KINVIS_BENCH_RENDER=1)
  endif()
endforeach()

# Writes a mesh as binary PLY in its own or a shuffled order (docs/PERFORMANCE.md, issue 19).
add_executable(write_mesh_ply write_mesh_ply.cpp)
target_link_libraries(write_mesh_ply PRIVATE kinvis_data kinvis_io)

# Writes a synthetic CT-like head of N^3 u16 samples as MetaImage (docs/PERFORMANCE.md, issue 19).
add_executable(write_scan write_scan.cpp)
