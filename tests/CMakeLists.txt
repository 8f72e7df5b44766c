# The tests: one table, one function. Labels: `fast` (the unit suites, ctest -L fast, seconds)
# and `slow` (40-digit kernel checks, regeneration, whole processes, install).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CRITERION REQUIRED IMPORTED_TARGET criterion)
# Criterion exits 0 when nothing ran: fail on that, and on an unknown option.
set(SOK3_TEST_GUARD "Tested: 0 |unrecognized option|unknown option")

# sok3_add_test(<name> LABEL fast|slow [SOURCES ...] [LIBS ...] [DEFS ...] [DEPENDS ...])
# A Criterion program tests/<name>.c or .cpp (unless SOURCES), linked with Criterion and LIBS.
# DEFS always receive SOK3_SOURCE_DIR; DEPENDS are programs the test runs.
function(sok3_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 T "" "LABEL" "SOURCES;LIBS;DEFS;DEPENDS")
  if(NOT T_SOURCES)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
      set(T_SOURCES ${name}.cpp)
    else()
      set(T_SOURCES ${name}.c)
    endif()
  endif()
  if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")  # the sanitizer sub-build (below)
    list(APPEND T_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/lsan_defaults.c)
  endif()
  add_executable(${name} ${T_SOURCES})
  if(T_SOURCES MATCHES "\\.cpp")
    target_compile_options(${name} PRIVATE -Wall -Wextra ${SOK3_WERROR})
  else()
    target_compile_options(${name} PRIVATE ${SOK3_C_FLAGS})
  endif()
  target_compile_definitions(${name} PRIVATE SOK3_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${T_DEFS}
    $<$<BOOL:${SOK3_DEVELOPER}>:SOK3_STRICT_TESTS>)  # tests/proc.h: no environment skips in CI
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} PkgConfig::CRITERION m)
  if(T_DEPENDS)
    add_dependencies(${name} ${T_DEPENDS})
  endif()
  if(T_LABEL STREQUAL "fast")
    set_property(GLOBAL APPEND PROPERTY SOK3_FAST_TESTS ${name})  # for test_sanitizers
  endif()
  add_test(NAME ${name} COMMAND ${name} --verbose=0 -j1)
  set_tests_properties(${name} PROPERTIES FAIL_REGULAR_EXPRESSION "${SOK3_TEST_GUARD}" TIMEOUT 600
    LABELS ${T_LABEL})
endfunction()

set(sok3gen_path SOK3GEN_PATH="$<TARGET_FILE:sok3gen>")
set(cli_path SOK3_CLI_PATH="$<TARGET_FILE:sok3_cli>")
set(ref_path SOK3REF_PATH="$<TARGET_FILE:sok3ref>")

# Unit suites (fast)
sok3_add_test(test_identities LABEL fast LIBS sok3_scenes sok3)
sok3_add_test(test_steppers   LABEL fast LIBS sok3_scenes sok3)
sok3_add_test(test_batch      LABEL fast LIBS sok3_scenes sok3)
sok3_add_test(test_precision  LABEL fast LIBS sok3ref_lib sok3)
sok3_add_test(test_elliptic   LABEL fast LIBS sok3ref_lib sok3)
sok3_add_test(test_order      LABEL fast LIBS sok3ref_lib sok3_scenes sok3)
add_test(NAME test_docs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_docs.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(test_docs PROPERTIES FAIL_REGULAR_EXPRESSION "FAIL:" LABELS fast TIMEOUT 60)
string(REPLACE ";" "," demo_scenes "${SOK3_SCENES}")
set(demo_models "")
foreach(m IN LISTS SOK3_MODELS)
  string(REPLACE ";" "," s "${SOK3_MODEL_SCENES_${m}}")
  string(APPEND demo_models "${m}:${s}|")
endforeach()
string(REGEX REPLACE "[|]$" "" demo_models "${demo_models}")
sok3_add_test(test_locale     LABEL slow SOURCES test_locale.c ${PROJECT_SOURCE_DIR}/apps/sok3/resolved.c LIBS sok3)
target_include_directories(test_locale PRIVATE ${PROJECT_SOURCE_DIR}/apps/sok3)
get_property(have_mpi GLOBAL PROPERTY SOK3_HAVE_MPI)
set(mpiexec_def "")
if(have_mpi AND MPIEXEC_EXECUTABLE)
  set(mpiexec_def SOK3_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# GMP's rationals are the reference of the ensemble's mean and sd (exact_moments.h; GMP comes with
# CLN, which the tests need)
find_path(GMP_INCLUDE_DIR gmp.h REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
# Debian's libxxhash is the reference of the checkpoint chunks' hash (apps/sok3/ensemble_hash.c)
find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
sok3_add_test(test_ensemble   LABEL slow SOURCES test_ensemble.c ${PROJECT_SOURCE_DIR}/apps/sok3/ensemble_g17.c
  ${PROJECT_SOURCE_DIR}/apps/sok3/ensemble_hash.c LIBS sok3 ${GMP_LIBRARY} ${XXHASH_LIBRARY}
  DEFS ${cli_path} ${sok3gen_path} ${mpiexec_def} DEPENDS sok3_cli sok3gen)
target_include_directories(test_ensemble PRIVATE ${PROJECT_SOURCE_DIR}/apps/sok3 ${GMP_INCLUDE_DIR} ${XXHASH_INCLUDE_DIR})
get_property(have_hdf5 GLOBAL PROPERTY SOK3_HAVE_HDF5)
if(have_hdf5)
  find_package(HDF5 COMPONENTS C QUIET)  # its variables, here too (apps/sok3 found it)
  target_compile_definitions(test_ensemble PRIVATE SOK3_HAVE_HDF5 ${HDF5_DEFINITIONS})
  target_include_directories(test_ensemble PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(test_ensemble PRIVATE ${HDF5_C_LIBRARIES})
endif()
# slow: 2^30 values go through the carries
sok3_add_test(test_ensemble_sums LABEL slow SOURCES test_ensemble_sums.c ${PROJECT_SOURCE_DIR}/apps/sok3/ensemble_sums.c
  LIBS ${GMP_LIBRARY})
target_include_directories(test_ensemble_sums PRIVATE ${PROJECT_SOURCE_DIR}/apps/sok3 ${PROJECT_SOURCE_DIR}/runtime/include
  ${GMP_INCLUDE_DIR}) # sok3/real.h: SOK3_CLONES
sok3_add_test(test_cli        LABEL fast LIBS sok3 DEFS ${cli_path} ${sok3gen_path} ${ref_path} SOK3_DEMO_SCENES="${demo_scenes}"
  DEPENDS sok3_cli sok3gen sok3ref)
# 40-digit kernel checks, references, whole programs (slow)
sok3_add_test(test_kernels    LABEL slow LIBS sok3gen_lib sok3_scenes sok3)
# 10^7 steps of LS and MK: the energy drift stays at round-off (MATH.md 4c)
sok3_add_test(test_drift      LABEL slow LIBS sok3_scenes sok3)
sok3_add_test(test_exact      LABEL slow LIBS sok3ref_lib sok3gen_lib sok3_scenes sok3)
# The 40-digit reference trajectory of paper_s4 on t = k/256, 0 <= t <= 30, computed once per ctest
# run by sok3ref (a fixture) for every test of test_attitude instead of once in each test process.
set(attitude_reference ${CMAKE_CURRENT_BINARY_DIR}/paper_s4_reference_256.csv)
add_test(NAME reference_for_test_attitude COMMAND sh -c "\"$1\" \"$2\" --dt 1/256 --t-end 30 > \"$3.tmp\" && mv \"$3.tmp\" \"$3\""
  sh $<TARGET_FILE:sok3ref> ${PROJECT_SOURCE_DIR}/scenes/paper_s4.toml ${attitude_reference})
set_tests_properties(reference_for_test_attitude PROPERTIES FIXTURES_SETUP attitude_reference LABELS slow COST 40)
sok3_add_test(test_attitude   LABEL slow LIBS sok3ref_lib sok3_scenes sok3
  DEFS SOK3_ATTITUDE_REFERENCE="${attitude_reference}" DEPENDS sok3ref)
set_tests_properties(test_attitude PROPERTIES FIXTURES_REQUIRED attitude_reference)
sok3_add_test(test_reference  LABEL slow LIBS sok3ref_lib)
sok3_add_test(test_scene_errors LABEL slow DEFS ${sok3gen_path} DEPENDS sok3gen)
sok3_add_test(test_regenerate LABEL slow DEFS ${sok3gen_path} SOK3_C_COMPILER="${CMAKE_C_COMPILER}"
  "SOK3_DEMO_MODELS=\"${demo_models}\"" DEPENDS sok3gen)
sok3_add_test(test_certify    LABEL slow LIBS sok3gen_lib)
get_property(paper_gsl GLOBAL PROPERTY SOK3_PAPER_GSL)
if(paper_gsl)
  set(paper_gsl SOK3_HAVE_GSL)
endif()
get_property(paper_sundials GLOBAL PROPERTY SOK3_PAPER_SUNDIALS)
if(paper_sundials)
  set(paper_sundials SOK3_HAVE_SUNDIALS)
endif()
sok3_add_test(test_paper      LABEL slow LIBS sok3_paper sok3_scenes sok3 DEFS ${cli_path} ${ref_path} ${paper_gsl}
  ${paper_sundials} SOK3_ATTITUDE_REFERENCE="${attitude_reference}" DEPENDS sok3_cli sok3ref)
set_tests_properties(test_paper PROPERTIES FIXTURES_REQUIRED attitude_reference)
# The sok3 command once more from the same source lists, in a sub-build for each variant of the
# reproducibility matrix (tests/variant): its trajectories must be byte-identical to the
# configured build's. GCC at -O0 and at -O3 -march=native (FMA, AVX-512 where the machine has
# them), and clang, when there is one, at -O2 and -O3 -march=native.
include(ExternalProject)
find_program(SOK3_CLANG NAMES clang clang-19 clang-18 clang-17 clang-16 clang-15 clang-14
  DOC "clang for the reproducibility matrix (test_reproducible)")
set(variant_libs m)
set(clang_flags "")
if(SOK3_HAVE_FLOAT128)
  list(APPEND variant_libs quadmath)
  # clang has __float128 but not GCC's quadmath.h: after its own headers, GCC's.
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=include OUTPUT_VARIABLE gcc_include
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(EXISTS "${gcc_include}/quadmath.h")
    set(clang_flags -idirafter ${gcc_include})
  endif()
endif()
set(variants o0:${CMAKE_C_COMPILER}:-O0 o3_native:${CMAKE_C_COMPILER}:-O3,-march=native)
if(SOK3_CLANG)
  list(APPEND variants clang_o2:${SOK3_CLANG}:-O2 clang_o3_native:${SOK3_CLANG}:-O3,-march=native)
else()
  message(STATUS "sok3: no clang: test_reproducible skips the clang variants")
endif()
set(cli_variants "")
set(variant_targets "")
foreach(v IN LISTS variants)
  string(REPLACE ":" ";" v ${v})
  list(GET v 0 name)
  list(GET v 1 compiler)
  list(GET v 2 flags)
  string(REPLACE "," ";" flags ${flags})
  if(name MATCHES "^clang")
    list(APPEND flags ${clang_flags})
  endif()
  ExternalProject_Add(sok3_${name}
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/variant
    BINARY_DIR ${CMAKE_CURRENT_BINARY_DIR}/sok3_${name}
    CMAKE_CACHE_ARGS -DCMAKE_C_COMPILER:FILEPATH=${compiler} -DCMAKE_BUILD_TYPE:STRING=
      -DSOK3_SOURCE_DIR:PATH=${PROJECT_SOURCE_DIR} -DSOK3_VARIANT_FLAGS:STRING=${flags}
      -DSOK3_VARIANT_RUNTIME_SOURCES:STRING=${SOK3_RUNTIME_SOURCES}
      "-DSOK3_VARIANT_KERNEL_SOURCES:STRING=${SOK3_PARAMETRIC_SOURCES};${SOK3_SCENE_KERNEL_SOURCES}"
      "-DSOK3_VARIANT_APP_SOURCES:STRING=${SOK3_CLI_SOURCES};${SOK3_PAPER_SOURCES}"
      "-DSOK3_VARIANT_INCLUDES:STRING=${PROJECT_SOURCE_DIR}/runtime/include;${PROJECT_SOURCE_DIR}/generated/parametric;${SOK3_CLI_INCLUDES};${SOK3_PAPER_INCLUDES}"
      -DSOK3_VARIANT_LIBS:STRING=${variant_libs}
    INSTALL_COMMAND "" BUILD_ALWAYS ON  # its own make decides what is out of date
    DEPENDS sok3_cli)  # scenes.c and report_template.c are written by this build's configure
  string(APPEND cli_variants "${name}:${CMAKE_CURRENT_BINARY_DIR}/sok3_${name}/sok3|")
  list(APPEND variant_targets sok3_${name})
endforeach()
string(REGEX REPLACE "[|]$" "" cli_variants "${cli_variants}")
set(clang_missing "")
if(NOT SOK3_CLANG)
  set(clang_missing SOK3_NO_CLANG)
endif()
sok3_add_test(test_reproducible LABEL slow LIBS sok3 DEFS ${cli_path} "SOK3_CLI_VARIANTS=\"${cli_variants}\""
  SOK3_DEMO_SCENES="${demo_scenes}" ${clang_missing} DEPENDS sok3_cli ${variant_targets})

# Install into a temporary prefix; build and run examples/attitude_sim against it (the installed
# sok3gen regenerates its scene) and examples/embedded with plain cc (tests/test_install.sh).
add_test(NAME test_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh
  ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_COMMAND} ${CMAKE_C_COMPILER})
set_tests_properties(test_install PROPERTIES FAIL_REGULAR_EXPRESSION "${SOK3_TEST_GUARD}|FAIL:" TIMEOUT 120
  LABELS slow)

# The libFuzzer targets of fuzz/, briefly (tests/test_fuzz.sh): only where clang links a
# libFuzzer program (Debian: clang and libclang-rt-<version>-dev), otherwise a skipped test.
find_program(SOK3_CLANG clang)
find_program(SOK3_CLANGXX clang++)
set(fuzz_ok FALSE)
if(SOK3_CLANG AND SOK3_CLANGXX)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe.c
    "#include <stddef.h>\n#include <stdint.h>\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n")
  execute_process(COMMAND ${SOK3_CLANG} -fsanitize=fuzzer,address,undefined ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe.c
    -o ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe RESULT_VARIABLE probe OUTPUT_QUIET ERROR_QUIET)
  if(probe EQUAL 0)
    set(fuzz_ok TRUE)
  endif()
endif()
if(fuzz_ok)
  add_test(NAME test_fuzz COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_fuzz.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
    ${CMAKE_COMMAND} ${SOK3_CLANG} ${SOK3_CLANGXX} $<IF:$<BOOL:${SOK3_DEVELOPER}>,ON,OFF>)
  set_tests_properties(test_fuzz PROPERTIES FAIL_REGULAR_EXPRESSION "FAIL:" TIMEOUT 900 LABELS slow)
else()
  message(STATUS "test_fuzz: skipped: no clang that links -fsanitize=fuzzer (install clang and libclang-rt-dev)")
  # a skip for users; in developer builds (CI), where setup-debian.sh installs clang, a failure
  add_test(NAME test_fuzz COMMAND sh -c "echo 'test_fuzz: skipped: no clang that links -fsanitize=fuzzer'; exit $<IF:$<BOOL:${SOK3_DEVELOPER}>,1,77>")
  set_tests_properties(test_fuzz PROPERTIES SKIP_RETURN_CODE 77 LABELS slow)
endif()

# The fast tier once more under AddressSanitizer and UndefinedBehaviorSanitizer (any report is a
# failure): this project in a sub-build (tests/sanitized) that builds only the fast suites and
# what they run; the one report from third-party code (CLN) is suppressed in tests/sanitizers/.
# LeakSanitizer's defaults (the CLN suppression, no summary on stderr) are compiled into every
# program of the sub-build (tests/sanitizers/lsan_defaults.c), so they hold under `env -i` too. The
# generator's and reference's C++ is instrumented without -g (the GiNaC headers make it slow).
option(SOK3_SANITIZERS "Build the fast tests under ASan+UBSan too (test_sanitizers)" ON)
if(SOK3_SANITIZERS)
  get_property(fast_tests GLOBAL PROPERTY SOK3_FAST_TESTS)
  set(san "-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer")
  if(CMAKE_GENERATOR MATCHES "Makefiles")
    set(build_fast $(MAKE) ${fast_tests})  # shares the parent's job slots
  else()
    set(build_fast ${CMAKE_COMMAND} --build <BINARY_DIR> --target ${fast_tests})
  endif()
  ExternalProject_Add(sok3_sanitized
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${CMAKE_CURRENT_BINARY_DIR}/sanitized
    CMAKE_CACHE_ARGS -DCMAKE_C_COMPILER:FILEPATH=${CMAKE_C_COMPILER} -DCMAKE_CXX_COMPILER:FILEPATH=${CMAKE_CXX_COMPILER}
      -DSOK3_TESTS:BOOL=ON -DSOK3_SANITIZERS:BOOL=OFF -DSOK3_DEVELOPER:BOOL=${SOK3_DEVELOPER}
      -DCMAKE_BUILD_TYPE:STRING=Sanitize "-DCMAKE_C_FLAGS_SANITIZE:STRING=-O1 -g ${san}"
      "-DCMAKE_CXX_FLAGS_SANITIZE:STRING=-O1 ${san}" "-DCMAKE_EXE_LINKER_FLAGS:STRING=${san}"
    BUILD_COMMAND ${build_fast}
    INSTALL_COMMAND "" BUILD_ALWAYS ON)
  add_test(NAME test_sanitizers COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${CMAKE_CURRENT_BINARY_DIR}/sanitized
    -L fast --output-on-failure)
  set_tests_properties(test_sanitizers PROPERTIES LABELS slow TIMEOUT 900 ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

# No timing history on a fresh clone: start the long tests first so that `ctest -j2` packs them
# (COST is a relative schedule weight, measured seconds on the development machine).
foreach(t IN ITEMS test_fuzz:120 test_scene_errors:22 test_regenerate:38 test_reference:19 test_install:19 test_certify:13
        test_kernels:11 test_identities:10)
  string(REPLACE ":" ";" t ${t})
  list(GET t 0 name)
  list(GET t 1 cost)
  set_tests_properties(${name} PROPERTIES COST ${cost})
endforeach()
