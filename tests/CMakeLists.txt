# One GoogleTest executable per layer directory; every *_test.cpp in it is part of it.
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# kinvis_add_tests(DIR LIBS ...): builds tests/DIR/*_test.cpp into kinvis_DIR_tests.
function(kinvis_add_tests dir)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(kinvis_${dir}_tests ${sources})
  target_include_directories(kinvis_${dir}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(kinvis_${dir}_tests PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(kinvis_${dir}_tests PRIVATE
    KINVIS_EXE="$<TARGET_FILE:kinvis>" KINVIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(kinvis_${dir}_tests kinvis)
  gtest_discover_tests(kinvis_${dir}_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${dir} ENVIRONMENT "KINVIS_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endfunction()

kinvis_add_tests(core LIBS kinvis_core)
kinvis_add_tests(mesh LIBS kinvis_mesh kinvis_data)
kinvis_add_tests(particles LIBS kinvis_particles kinvis_data)
find_package(ZLIB REQUIRED)  # the volume tests compress samples as MetaImage writers do
kinvis_add_tests(io LIBS kinvis_io ZLIB::ZLIB)
kinvis_add_tests(volume LIBS kinvis_volume kinvis_particles kinvis_data)
kinvis_add_tests(cli LIBS kinvis_core kinvis_app)
kinvis_add_tests(bake LIBS kinvis_bake kinvis_data)
if(KINVIS_BUILD_RENDER)
  kinvis_add_tests(api LIBS kinvis_api)
  kinvis_add_tests(render LIBS kinvis_render kinvis_play kinvis_bake kinvis_data kinvis_io)
  kinvis_add_tests(viewer LIBS kinvis_core kinvis_app)
endif()
kinvis_add_tests(study LIBS kinvis_study)
add_subdirectory(study)

# The user-like volumes as files (documentation images, trying kinvis by hand).
add_executable(write_user_volumes support/write_user_volumes.cpp)
target_include_directories(write_user_volumes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(write_user_volumes PRIVATE kinvis_io)

# The Python package's tests (tests/python, pytest): one CTest test per file, run against the
# build tree's package and program.
if(KINVIS_BUILD_PYTHON)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${python_tests})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;KINVIS_EXE=$<TARGET_FILE:kinvis>;KINVIS_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

# The ParaView plugin's tests (tests/paraview, docs/paraview.md): pytest inside pvpython, and the
# two-rank run under mpiexec + pvbatch, whenever ParaView is installed (scripts/install-deps does).
find_program(KINVIS_PVPYTHON pvpython)
find_program(KINVIS_PVBATCH pvbatch)
find_program(KINVIS_MPIEXEC mpiexec)
find_program(KINVIS_XVFB_RUN xvfb-run)
if(KINVIS_BUILD_PYTHON AND KINVIS_PVPYTHON)
  set(paraview_env "KINVIS_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
  add_test(NAME paraview.filters
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/kinvis-paraview ${KINVIS_PVPYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/paraview/run_tests.py)
  set_tests_properties(paraview.filters PROPERTIES LABELS paraview TIMEOUT 300 ENVIRONMENT "${paraview_env}")
  find_program(KINVIS_PARAVIEW_GUI paraview)
  if(KINVIS_PARAVIEW_GUI AND KINVIS_XVFB_RUN)
    add_test(NAME paraview.gui COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview/gui_check.sh)
    # Display numbers of their own (the viewer tests take 100..899 by process id), and one X test
    # of ParaView's at a time.
    set_tests_properties(paraview.gui PROPERTIES LABELS paraview TIMEOUT 300 ENVIRONMENT "${paraview_env}"
      RESOURCE_LOCK paraview_x)
  endif()
  if(KINVIS_PVBATCH AND KINVIS_MPIEXEC AND KINVIS_XVFB_RUN)
    add_test(NAME paraview.two_ranks
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview/two_ranks.sh ${CMAKE_CURRENT_SOURCE_DIR}/paraview/ranks_check.py)
    set_tests_properties(paraview.two_ranks PROPERTIES LABELS paraview TIMEOUT 300 ENVIRONMENT "${paraview_env}"
      RESOURCE_LOCK paraview_x)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp/paraview_ranks_image)
    add_test(NAME paraview.two_ranks_image
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview/two_ranks.sh ${CMAKE_CURRENT_SOURCE_DIR}/paraview/ranks_image.py
              ${CMAKE_CURRENT_BINARY_DIR}/tmp/paraview_ranks_image)
    set_tests_properties(paraview.two_ranks_image PROPERTIES LABELS paraview TIMEOUT 300
      ENVIRONMENT "${paraview_env}" RESOURCE_LOCK paraview_x)
  endif()
endif()
