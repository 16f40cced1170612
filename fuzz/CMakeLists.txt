# libFuzzer targets (issue 18): one per parser, each a small LLVMFuzzerTestOneInput in this
# directory. Built only with -DKINVIS_FUZZ=ON and clang (`make fuzz`); never by `make test`.
# A target accepts an InputError (the one-line exit 2 of the program); any other exception, a
# crash, a sanitizer report, a leak or a hang is a finding.

# kinvis_fuzz_target(NAME SOURCE [DEFS ...] [LIBS ...])
function(kinvis_fuzz_target name source)
  cmake_parse_arguments(ARG "" "" "DEFS;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${source})
  target_compile_definitions(fuzz_${name} PRIVATE ${ARG_DEFS})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND KINVIS_FUZZ_TARGETS fuzz_${name})
  set(KINVIS_FUZZ_TARGETS ${KINVIS_FUZZ_TARGETS} PARENT_SCOPE)
endfunction()

# Meshes: our preflight, then assimp (loadMeshFile on a temporary file with the extension).
foreach(ext obj ply stl off gltf glb)
  kinvis_fuzz_target(mesh_${ext} mesh_fuzz.cpp DEFS FUZZ_EXT=".${ext}" LIBS kinvis_io)
endforeach()

# Volumes: our header checks, then ITK (loadVolume on a temporary file with the extension).
if(KINVIS_BUILD_VOLUME_IO)
  foreach(ext mha nrrd nii nii.gz vtk)
    string(REPLACE "." "_" id ${ext})
    kinvis_fuzz_target(volume_${id} volume_fuzz.cpp DEFS FUZZ_EXT=".${ext}" LIBS kinvis_io)
  endforeach()
  # Detached headers: the header is the input, its data file a fixed one beside it.
  kinvis_fuzz_target(volume_mhd volume_fuzz.cpp DEFS FUZZ_EXT=".mhd" FUZZ_DETACHED=1 LIBS kinvis_io)
  kinvis_fuzz_target(volume_nhdr volume_fuzz.cpp DEFS FUZZ_EXT=".nhdr" FUZZ_DETACHED=1 LIBS kinvis_io)
  # A DICOM series of one file (a directory holding the input as slice0000.dcm).
  kinvis_fuzz_target(volume_dicom volume_fuzz.cpp DEFS FUZZ_EXT=".dcm" FUZZ_DICOM=1 LIBS kinvis_io)
endif()
kinvis_fuzz_target(volume_raw raw_volume_fuzz.cpp LIBS kinvis_io)

# Text formats.
kinvis_fuzz_target(transfer_function transfer_function_fuzz.cpp LIBS kinvis_volume)
kinvis_fuzz_target(answers_csv answers_csv_fuzz.cpp LIBS kinvis_study)
kinvis_fuzz_target(preset preset_fuzz.cpp LIBS kinvis_app)
kinvis_fuzz_target(bake_manifest bake_manifest_fuzz.cpp LIBS kinvis_app)
kinvis_fuzz_target(study_http study_http_fuzz.cpp LIBS kinvis_app)
# The target includes cmd_study_serve.cpp whole (for its request handler): kinvis_app is then
# built file by file, so that the archive member holding that file is not linked in beside it.
set_target_properties(kinvis_app PROPERTIES UNITY_BUILD OFF)

# The bake's binary files.
foreach(kind tracks atlas_mesh surface_texture texture_layers volume_bin temporal_codec)
  kinvis_fuzz_target(bake_${kind} bake_binary_fuzz.cpp DEFS FUZZ_KIND_${kind}=1 LIBS kinvis_bake)
endforeach()

# Small valid files of every format: the seed corpora (scripts/make-fuzz-seeds runs it).
add_executable(make_fuzz_seeds make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE kinvis_app kinvis_io kinvis_bake)

file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "")
foreach(t ${KINVIS_FUZZ_TARGETS})
  file(APPEND ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${t}\n")
endforeach()
