# The sok3 command (list | info | run | paper) and its compiled-in demo scenes.

# sok3_scenes: the demo scenes' kernels and their table (scenes.h), for the command, the paper
# application, the tests and the benchmarks. Not installed: applications generate their own.
set(scene_sources "")
set(scene_includes ${CMAKE_CURRENT_SOURCE_DIR})
set(SOK3_SCENE_INCLUDES "")
set(SOK3_SCENE_ENTRIES "")
foreach(m IN LISTS SOK3_MODELS)
  list(APPEND scene_sources ${PROJECT_SOURCE_DIR}/generated/${m}/sok3_${m}.c)
  list(APPEND scene_includes ${PROJECT_SOURCE_DIR}/generated/${m})
  string(APPEND SOK3_SCENE_INCLUDES "#include \"sok3_${m}.h\"\n")
  foreach(s IN LISTS SOK3_MODEL_SCENES_${m})
    string(APPEND SOK3_SCENE_ENTRIES "    &sok3_scene_${s},\n")
  endforeach()
endforeach()
configure_file(scenes.c.in ${CMAKE_CURRENT_BINARY_DIR}/scenes.c @ONLY)
add_library(sok3_scene_kernels OBJECT ${scene_sources})
target_include_directories(sok3_scene_kernels PUBLIC ${scene_includes})
target_link_libraries(sok3_scene_kernels PUBLIC sok3)
target_compile_options(sok3_scene_kernels PRIVATE ${SOK3_GENERATED_FLAGS})
add_library(sok3_scenes STATIC ${CMAKE_CURRENT_BINARY_DIR}/scenes.c $<TARGET_OBJECTS:sok3_scene_kernels>)
target_include_directories(sok3_scenes PUBLIC ${scene_includes})
target_link_libraries(sok3_scenes PUBLIC sok3)
target_compile_options(sok3_scenes PRIVATE ${SOK3_C_FLAGS})

set(cli_sources cli.c resolved.c ensemble.c ensemble_file.c ensemble_g17.c ensemble_hash.c ensemble_mem.c ensemble_sums.c)
add_executable(sok3_cli ${cli_sources})
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")  # LeakSanitizer's defaults (tests/CMakeLists.txt)
  target_sources(sok3_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/sanitizers/lsan_defaults.c)
endif()
set_target_properties(sok3_cli PROPERTIES OUTPUT_NAME sok3 EXPORT_NAME cli)
target_compile_options(sok3_cli PRIVATE ${SOK3_C_FLAGS})
target_link_libraries(sok3_cli PRIVATE sok3_paper sok3_scenes sok3)
# `sok3 ensemble` runs its samples on every core with OpenMP when the compiler has it (gcc does:
# libgomp); without it, on one (the results are the same bits either way).
find_package(OpenMP COMPONENTS C QUIET)
if(OpenMP_C_FOUND)
  target_link_libraries(sok3_cli PRIVATE OpenMP::OpenMP_C)
endif()
# Every sample's states in HDF5 (output.format = "hdf5", Debian's libhdf5-dev) when found; CSV
# otherwise.
find_package(HDF5 COMPONENTS C QUIET)
if(HDF5_FOUND)
  message(STATUS "sok3: HDF5 ${HDF5_VERSION} found: sok3 ensemble can write samples.h5")
  target_include_directories(sok3_cli PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(sok3_cli PRIVATE ${HDF5_C_LIBRARIES})
  target_compile_definitions(sok3_cli PRIVATE SOK3_HAVE_HDF5 ${HDF5_DEFINITIONS})
  set_property(GLOBAL PROPERTY SOK3_HAVE_HDF5 ON)
endif()
# ... and across machines with MPI (Debian's OpenMPI) when found: `mpirun -np N sok3 ensemble FILE`
# splits the chunks by index (the results are the same bits for any N). Without it the command
# runs on one machine.
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND)
  message(STATUS "sok3: MPI ${MPI_C_VERSION} found: sok3 ensemble runs under mpirun")
  target_link_libraries(sok3_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(sok3_cli PRIVATE SOK3_HAVE_MPI)
  set_property(GLOBAL PROPERTY SOK3_HAVE_MPI ON)
endif()

# For test_reproducible, which builds the same sources with other flags and compilers.
list(TRANSFORM cli_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(SOK3_CLI_SOURCES ${cli_sources} ${CMAKE_CURRENT_BINARY_DIR}/scenes.c PARENT_SCOPE)
set(SOK3_SCENE_KERNEL_SOURCES ${scene_sources} PARENT_SCOPE)
set(SOK3_CLI_INCLUDES ${scene_includes} PARENT_SCOPE)
