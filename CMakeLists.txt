cmake_minimum_required(VERSION 3.25)
project(kinvis VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(KINVIS_NATIVE "Optimise for this machine's CPU (-march=native); off for portable binaries" ON)
option(KINVIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KINVIS_BUILD_RENDER "Build the OpenGL renderer and the commands that use it" ON)
option(KINVIS_BUILD_VOLUME_IO "Build the ITK volume readers" ON)
option(KINVIS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(KINVIS_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(KINVIS_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; `make fuzz`)" OFF)
option(KINVIS_TSAN "Build with ThreadSanitizer (`make tsan`)" OFF)
option(KINVIS_UNITY_BUILD "Compile each library's files in batches (unity build): the headers they share, and the inline code they use, are compiled once per batch" ON)
option(KINVIS_BUILD_PYTHON "Build the Python package when pybind11 and the Python headers are found" ON)

# The Python package (python/, docs/python.md) links the static libraries into one extension
# module, so everything is compiled position-independent when it is built. Debian's own Python
# (with its numpy, meshio, nibabel, vtk) is preferred to any other python3 on the PATH.
if(KINVIS_BUILD_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "kinvis: pybind11 or the Python headers not found; the Python package is not built")
    set(KINVIS_BUILD_PYTHON OFF)
  endif()
endif()

add_compile_options(-Wall -Wextra -fno-math-errno)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()
if(KINVIS_NATIVE)
  add_compile_options(-march=native)
endif()
if(KINVIS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(KINVIS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KINVIS_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14 CC=clang-14")
  endif()
  # Everything is instrumented for coverage and checked by ASan + UBSan; only the fuzz targets
  # link libFuzzer's main (fuzz/CMakeLists.txt).
  # -O1 and line tables only: quick to build on a small machine, still fast enough to fuzz.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -O1 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()
if(KINVIS_TSAN)
  # ThreadSanitizer. With clang, OpenMP is LLVM's libomp, which tells TSan about its own
  # synchronisation (through the Archer tool, loaded at run time): gcc's libgomp is not
  # instrumented and gives false races on every parallel loop (docs/hardening.md).
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -O1 -gline-tables-only)
  add_link_options(-fsanitize=thread)
endif()

find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(OpenMP REQUIRED)

include(cmake/kinvis_layer.cmake)

# The libraries and the program are compiled in batches of files (KINVIS_UNITY_BUILD): CLI11,
# nlohmann/json, ITK and Eigen are header libraries whose inline code every file that uses them
# compiles and optimises again, most of the build's time (docs/PERFORMANCE.md, "make demo").
# The tests, benchmarks and fuzz targets below are compiled file by file.
set(CMAKE_UNITY_BUILD ${KINVIS_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
# A static library's files compile without waiting for the libraries it links, so both cores
# are busy from the start of a fresh build.
set(CMAKE_OPTIMIZE_DEPENDENCIES ON)

# The core layers: a compiler, Eigen and OpenMP only (STYLE.md point 1).
kinvis_add_layer(core DEPS Eigen3::Eigen OpenMP::OpenMP_CXX)
kinvis_add_layer(mesh DEPS kinvis_core)
# The line field silences a GCC 12 false positive inside Eigen for its whole file; compiled on
# its own, so that the pragma reaches no other file.
set_source_files_properties(src/kinvis/mesh/line_field.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
kinvis_add_layer(volume DEPS kinvis_core)
kinvis_add_layer(particles DEPS kinvis_mesh kinvis_volume)
kinvis_add_layer(look DEPS kinvis_particles)
kinvis_add_layer(data DEPS kinvis_mesh kinvis_volume)
kinvis_add_layer(study DEPS kinvis_data)
kinvis_add_layer(bake DEPS kinvis_particles kinvis_look)

# Layers on top, each with its own libraries.
add_subdirectory(src/kinvis/io)
if(KINVIS_BUILD_RENDER)
  add_subdirectory(src/kinvis/render)
  add_subdirectory(src/kinvis/play)
endif()
add_subdirectory(src/kinvis/api)
add_subdirectory(apps/kinvis)
set(CMAKE_UNITY_BUILD OFF)
if(KINVIS_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(KINVIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KINVIS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(KINVIS_FUZZ)
  add_subdirectory(fuzz)
endif()
