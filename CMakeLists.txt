cmake_minimum_required(VERSION 3.20)
project(sok3 VERSION 0.1 LANGUAGES C)

# The default build compiles generated/ as checked in and needs only a C compiler.
#   -DSOK3_TESTS=ON        Criterion tests (needs Criterion, and GiNaC/CLN/toml++ for the
#                          generator tests: the 40-digit kernel checks and the regeneration diff)
#   -DSOK3_REGENERATE=ON   build sok3gen and add the target `regenerate` (rewrites generated/)
option(SOK3_TESTS "Build the Criterion tests" OFF)
option(SOK3_REGENERATE "Build sok3gen and the regenerate target" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Reproducible floating point: no contraction into FMA, never -ffast-math.
set(SOK3_C_FLAGS -Wall -Wextra -Wpedantic -Werror -ffp-contract=off)
set(SOK3_GENERATED_FLAGS ${SOK3_C_FLAGS} -Wconversion -Wdouble-promotion)

# ---- generated models (checked in) ----
set(SOK3_SCENES paper_s4 free_body stabilized_s7 three_gains definite_k)
set(SOK3_MODEL_SOURCES generated/parametric/sok3_parametric.c)
set(SOK3_MODEL_INCLUDES ${CMAKE_SOURCE_DIR}/generated/parametric)
foreach(s IN LISTS SOK3_SCENES)
  list(APPEND SOK3_MODEL_SOURCES generated/${s}/sok3_${s}.c)
  list(APPEND SOK3_MODEL_INCLUDES ${CMAKE_SOURCE_DIR}/generated/${s})
endforeach()
add_library(sok3_models OBJECT ${SOK3_MODEL_SOURCES})
target_include_directories(sok3_models PUBLIC ${CMAKE_SOURCE_DIR}/runtime/include ${SOK3_MODEL_INCLUDES})
target_compile_options(sok3_models PRIVATE ${SOK3_GENERATED_FLAGS})
set_target_properties(sok3_models PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The table of compiled-in scenes.
set(SOK3_SCENE_INCLUDES "")
set(SOK3_SCENE_ENTRIES "")
foreach(s IN LISTS SOK3_SCENES)
  string(APPEND SOK3_SCENE_INCLUDES "#include \"sok3_${s}.h\"\n")
  string(APPEND SOK3_SCENE_ENTRIES "    &sok3_${s},\n")
endforeach()
configure_file(runtime/scene_table.c.in ${CMAKE_BINARY_DIR}/scene_table.c @ONLY)

# ---- libsok3 (runtime) ----
add_library(sok3 STATIC runtime/model.c runtime/steppers.c runtime/trajectory.c runtime/attitude.c runtime/scene_file.c runtime/elliptic.c runtime/paper.c ${CMAKE_BINARY_DIR}/scene_table.c $<TARGET_OBJECTS:sok3_models>)
# Installed: PREFIX/include (sok3/*.h) and PREFIX/include/sok3/generated/<scene> (sok3_<scene>.h).
set(SOK3_INSTALL_INCLUDES include include/sok3/generated/parametric)
foreach(s IN LISTS SOK3_SCENES)
  list(APPEND SOK3_INSTALL_INCLUDES include/sok3/generated/${s})
endforeach()
target_include_directories(sok3 PUBLIC "$<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/runtime/include;${SOK3_MODEL_INCLUDES}>"
  "$<INSTALL_INTERFACE:${SOK3_INSTALL_INCLUDES}>")
target_compile_options(sok3 PRIVATE ${SOK3_C_FLAGS})
target_link_libraries(sok3 PUBLIC m)
# Optional: GSL's odeiv2 steppers, the peers in `sok3 paper`'s work-precision figure (runtime/paper.c).
# Build-tree only: installed consumers of libsok3 do not pull paper.o, so they need no GSL.
find_package(GSL QUIET)
if(GSL_FOUND)
  message(STATUS "sok3: GSL ${GSL_VERSION} found: sok3 paper measures the odeiv2 peers")
  target_compile_definitions(sok3 PUBLIC $<BUILD_INTERFACE:SOK3_HAVE_GSL>)
  target_link_libraries(sok3 PRIVATE $<BUILD_INTERFACE:GSL::gsl>)
endif()

add_executable(sok3_cli runtime/cli.c)
set_target_properties(sok3_cli PROPERTIES OUTPUT_NAME sok3 EXPORT_NAME cli)
target_compile_options(sok3_cli PRIVATE ${SOK3_C_FLAGS})
target_link_libraries(sok3_cli PRIVATE sok3)

# ---- generator (GiNaC) ----
if(SOK3_REGENERATE OR SOK3_TESTS)
  enable_language(CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln tomlplusplus)
  add_library(sok3gen_lib STATIC generator/scene.cpp generator/derive.cpp generator/certify.cpp generator/emit.cpp)
  target_include_directories(sok3gen_lib PUBLIC ${CMAKE_SOURCE_DIR}/generator)
  target_link_libraries(sok3gen_lib PUBLIC PkgConfig::GINAC)
  target_compile_options(sok3gen_lib PRIVATE -Wall -Wextra -Wpedantic -Werror)
  add_executable(sok3gen generator/main.cpp)
  target_link_libraries(sok3gen PRIVATE sok3gen_lib)
  target_compile_options(sok3gen PRIVATE -Wall -Wextra -Wpedantic -Werror)
  target_compile_definitions(sok3gen PRIVATE SOK3_TEMPLATE_DIR="${CMAKE_SOURCE_DIR}/templates")
  add_library(sok3ref_lib STATIC reference/taylor.cpp reference/elliptic.cpp)
  target_include_directories(sok3ref_lib PUBLIC ${CMAKE_SOURCE_DIR}/reference)
  target_link_libraries(sok3ref_lib PUBLIC sok3gen_lib)
  target_compile_options(sok3ref_lib PRIVATE -Wall -Wextra -Wpedantic -Werror)
  add_executable(sok3ref reference/sok3ref.cpp)
  target_link_libraries(sok3ref PRIVATE sok3ref_lib)
  target_compile_options(sok3ref PRIVATE -Wall -Wextra -Wpedantic -Werror)
  set(regen_commands "")
  foreach(s IN LISTS SOK3_SCENES)
    list(APPEND regen_commands COMMAND sok3gen ${CMAKE_SOURCE_DIR}/scenes/${s}.toml -o ${CMAKE_SOURCE_DIR}/generated/${s})
  endforeach()
  add_custom_target(regenerate ${regen_commands}
    COMMAND sok3gen --parametric -o ${CMAKE_SOURCE_DIR}/generated/parametric
    DEPENDS sok3gen WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    COMMENT "Regenerating generated/ from scenes/ and templates/")
endif()

# ---- install: cmake --install build --prefix P (README "Use it from your project") ----
# libsok3, its headers and the compiled-in scenes' headers, the sok3 command, sok3gen (when built)
# and its templates, the CMake package sok3::sok3 (+ sok3::sok3gen, sok3_add_scene) and sok3.pc.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(SOK3_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sok3)
set(SOK3_EXPORTED sok3 sok3_cli)
if(TARGET sok3gen)
  list(APPEND SOK3_EXPORTED sok3gen)
endif()
install(TARGETS ${SOK3_EXPORTED} EXPORT sok3Targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY runtime/include/sok3 DESTINATION include FILES_MATCHING PATTERN "*.h")
foreach(s IN LISTS SOK3_SCENES ITEMS parametric)
  install(FILES generated/${s}/sok3_${s}.h DESTINATION include/sok3/generated/${s})
endforeach()
install(DIRECTORY templates/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sok3/templates)
install(EXPORT sok3Targets NAMESPACE sok3:: DESTINATION ${SOK3_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/sok3ConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES cmake/sok3Config.cmake cmake/sok3Functions.cmake ${CMAKE_BINARY_DIR}/sok3ConfigVersion.cmake
  DESTINATION ${SOK3_CMAKE_DIR})
set(SOK3_PC_CFLAGS "-I\${includedir}")
foreach(s IN LISTS SOK3_SCENES ITEMS parametric)
  string(APPEND SOK3_PC_CFLAGS " -I\${includedir}/sok3/generated/${s}")
endforeach()
file(RELATIVE_PATH SOK3_PC_UP /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)  # relocatable: prefix from pcfiledir
string(REGEX REPLACE "/$" "" SOK3_PC_UP "${SOK3_PC_UP}")
configure_file(cmake/sok3.pc.in ${CMAKE_BINARY_DIR}/sok3.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/sok3.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- tests ----
if(SOK3_TESTS)
  enable_testing()
  pkg_check_modules(CRITERION REQUIRED IMPORTED_TARGET criterion)
  # Criterion exits 0 when nothing ran: fail on that, and on an unknown option.
  set(SOK3_TEST_GUARD "Tested: 0 |unrecognized option|unknown option")
  function(sok3_test name)
    add_test(NAME ${name} COMMAND ${name} --verbose=0 -j1)
    set_tests_properties(${name} PROPERTIES FAIL_REGULAR_EXPRESSION "${SOK3_TEST_GUARD}" TIMEOUT 600)
  endfunction()

  add_executable(test_scene_errors tests/test_scene_errors.c)
  target_compile_options(test_scene_errors PRIVATE ${SOK3_C_FLAGS})
  target_compile_definitions(test_scene_errors PRIVATE SOK3GEN_PATH="$<TARGET_FILE:sok3gen>")
  target_link_libraries(test_scene_errors PRIVATE PkgConfig::CRITERION)
  add_dependencies(test_scene_errors sok3gen)
  sok3_test(test_scene_errors)

  add_executable(test_identities tests/test_identities.c)
  target_compile_options(test_identities PRIVATE ${SOK3_C_FLAGS})
  target_link_libraries(test_identities PRIVATE sok3 PkgConfig::CRITERION m)
  sok3_test(test_identities)

  add_executable(test_steppers tests/test_steppers.c)
  target_compile_options(test_steppers PRIVATE ${SOK3_C_FLAGS})
  target_link_libraries(test_steppers PRIVATE sok3 PkgConfig::CRITERION m)
  sok3_test(test_steppers)

  add_executable(test_cli tests/test_cli.c)
  target_compile_options(test_cli PRIVATE ${SOK3_C_FLAGS})
  target_compile_definitions(test_cli PRIVATE SOK3_CLI_PATH="$<TARGET_FILE:sok3_cli>" SOK3_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(test_cli PRIVATE PkgConfig::CRITERION m)
  add_dependencies(test_cli sok3_cli)
  sok3_test(test_cli)

  add_executable(test_paper tests/test_paper.c)
  target_compile_options(test_paper PRIVATE ${SOK3_C_FLAGS})
  target_compile_definitions(test_paper PRIVATE SOK3_CLI_PATH="$<TARGET_FILE:sok3_cli>"
    SOK3REF_PATH="$<TARGET_FILE:sok3ref>" SOK3_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(test_paper PRIVATE sok3 PkgConfig::CRITERION m)
  add_dependencies(test_paper sok3_cli sok3ref)
  sok3_test(test_paper)

  add_executable(test_reproducible tests/test_reproducible.c)
  target_compile_options(test_reproducible PRIVATE ${SOK3_C_FLAGS})
  target_compile_definitions(test_reproducible PRIVATE SOK3_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SOK3_BINARY_DIR="${CMAKE_BINARY_DIR}" SOK3_C_COMPILER="${CMAKE_C_COMPILER}")
  target_link_libraries(test_reproducible PRIVATE PkgConfig::CRITERION)
  sok3_test(test_reproducible)

  add_executable(test_order tests/test_order.cpp)
  target_compile_options(test_order PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(test_order PRIVATE SOK3_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(test_order PRIVATE sok3ref_lib sok3 PkgConfig::CRITERION)
  sok3_test(test_order)

  add_executable(test_kernels tests/test_kernels.cpp)
  target_compile_options(test_kernels PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(test_kernels PRIVATE SOK3_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(test_kernels PRIVATE sok3gen_lib sok3 PkgConfig::CRITERION)
  sok3_test(test_kernels)

  add_executable(test_regenerate tests/test_regenerate.c)
  target_compile_options(test_regenerate PRIVATE ${SOK3_C_FLAGS})
  target_compile_definitions(test_regenerate PRIVATE SOK3GEN_PATH="$<TARGET_FILE:sok3gen>"
    SOK3_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SOK3_C_COMPILER="${CMAKE_C_COMPILER}")
  target_link_libraries(test_regenerate PRIVATE PkgConfig::CRITERION)
  add_dependencies(test_regenerate sok3gen)
  sok3_test(test_regenerate)

  add_executable(test_reference tests/test_reference.cpp)
  target_compile_options(test_reference PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(test_reference PRIVATE SOK3_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(test_reference PRIVATE sok3ref_lib PkgConfig::CRITERION)
  sok3_test(test_reference)

  add_executable(test_attitude tests/test_attitude.cpp)
  target_compile_options(test_attitude PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(test_attitude PRIVATE SOK3_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(test_attitude PRIVATE sok3ref_lib sok3 PkgConfig::CRITERION)
  sok3_test(test_attitude)

  # Install into a temporary prefix; build and run examples/attitude_sim against it (the installed
  # sok3gen regenerates its scene) and examples/embedded with plain cc (tests/test_install.sh).
  add_test(NAME test_install COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_install.sh
    ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_COMMAND} ${CMAKE_C_COMPILER})
  set_tests_properties(test_install PROPERTIES FAIL_REGULAR_EXPRESSION "${SOK3_TEST_GUARD}|FAIL:" TIMEOUT 120)
endif()

# ---- benchmarks (print measured figures; not tests) ----
add_executable(bench_steppers bench/bench_steppers.c)
target_compile_options(bench_steppers PRIVATE ${SOK3_C_FLAGS})
target_link_libraries(bench_steppers PRIVATE sok3 m)
add_executable(bench_attitude bench/bench_attitude.c)
target_compile_options(bench_attitude PRIVATE ${SOK3_C_FLAGS})
target_link_libraries(bench_attitude PRIVATE sok3 m)
target_include_directories(bench_attitude PRIVATE ${CMAKE_SOURCE_DIR}/runtime)  # paper_table1.h
if(TARGET sok3ref)
  # `cmake --build build --target bench`: the 40-digit reference, then the figures.
  add_custom_target(bench
    COMMAND sok3ref ${CMAKE_SOURCE_DIR}/scenes/paper_s4.toml --dt 1/8 --t-end 30 > ${CMAKE_BINARY_DIR}/paper_s4_reference.csv
    COMMAND bench_steppers --reference ${CMAKE_BINARY_DIR}/paper_s4_reference.csv
    COMMAND bench_attitude --reference ${CMAKE_BINARY_DIR}/paper_s4_reference.csv
    DEPENDS sok3ref bench_steppers bench_attitude USES_TERMINAL)
endif()
