# The Python package `kinvis` (docs/python.md): the extension module kinvis._kinvis over the
# public API (kinvis_api), and the pure-Python parts beside it. The build tree's python/
# directory is importable as it is (PYTHONPATH=build/python); `pip install .` from the source
# tree builds the same through setup.py.
pybind11_add_module(kinvis_python MODULE
  src/module.cpp src/options.cpp src/simulation.cpp src/render.cpp src/bake.cpp)
set_target_properties(kinvis_python PROPERTIES OUTPUT_NAME _kinvis
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/kinvis)
target_link_libraries(kinvis_python PRIVATE kinvis_api kinvis_io kinvis_data)
target_compile_options(kinvis_python PRIVATE -fvisibility=hidden)
if(NOT KINVIS_BUILD_RENDER)
  message(FATAL_ERROR "the Python package needs the renderer (KINVIS_BUILD_RENDER=ON) or KINVIS_BUILD_PYTHON=OFF")
endif()

# The pure-Python files, copied next to the module at build time.
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kinvis/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/kinvis/py.typed)
set(copied "")
foreach(f ${package_files})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/kinvis/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${CMAKE_BINARY_DIR}/python/kinvis/${name}
    DEPENDS ${f} VERBATIM)
  list(APPEND copied ${CMAKE_BINARY_DIR}/python/kinvis/${name})
endforeach()
add_custom_target(kinvis_python_files ALL DEPENDS ${copied})
add_dependencies(kinvis_python kinvis_python_files)

# The type stubs, written from their template once the module is built: the keyword TypedDicts
# come from the module's option schema (write_stubs.py), so a new schema row needs no stub line.
set(stubs ${CMAKE_BINARY_DIR}/python/kinvis/_kinvis.pyi)
add_custom_command(OUTPUT ${stubs}
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/write_stubs.py
          ${CMAKE_CURRENT_SOURCE_DIR}/kinvis/_kinvis.pyi.in ${stubs}
  DEPENDS kinvis_python kinvis_python_files ${CMAKE_CURRENT_SOURCE_DIR}/write_stubs.py
          ${CMAKE_CURRENT_SOURCE_DIR}/kinvis/_kinvis.pyi.in
  VERBATIM)
add_custom_target(kinvis_python_stubs ALL DEPENDS ${stubs})
