# libFuzzer targets (fuzz/README.md), built only by a sub-build configured with clang and
# -DSOK3_FUZZ=ON; the top-level CMakeLists.txt then instruments everything with ASan, UBSan and
# libFuzzer's coverage, and builds nothing else.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZ_GINAC REQUIRED IMPORTED_TARGET ginac cln)
pkg_check_modules(FUZZ_TOML REQUIRED tomlplusplus)

# The part of the runtime that resolved.c's method look-ups pull in, in double and long double:
# clang does not find GCC's quadmath.h, and no target needs binary128.
set(rt ${PROJECT_SOURCE_DIR}/runtime)
add_library(sok3_fuzz_runtime STATIC ${rt}/system.c ${rt}/status.c ${rt}/elliptic.c ${rt}/steppers.c ${rt}/attitude.c)
target_include_directories(sok3_fuzz_runtime PUBLIC ${rt}/include PRIVATE ${PROJECT_SOURCE_DIR}/generated/parametric)
target_compile_definitions(sok3_fuzz_runtime PUBLIC SOK3_NO_FLOAT128)
target_compile_options(sok3_fuzz_runtime PRIVATE ${SOK3_C_FLAGS} ${SOK3_RUNTIME_FP_FLAGS})
target_link_libraries(sok3_fuzz_runtime PUBLIC m)

# The C reader of resolved scenes.
add_library(sok3_fuzz_resolved STATIC ${PROJECT_SOURCE_DIR}/apps/sok3/resolved.c)
target_include_directories(sok3_fuzz_resolved PUBLIC ${PROJECT_SOURCE_DIR}/apps/sok3)
target_link_libraries(sok3_fuzz_resolved PUBLIC sok3_fuzz_runtime)
target_compile_options(sok3_fuzz_resolved PRIVATE ${SOK3_C_FLAGS})

# The C reader of resolved ensembles.
add_library(sok3_fuzz_ensemble STATIC ${PROJECT_SOURCE_DIR}/apps/sok3/ensemble_file.c)
target_link_libraries(sok3_fuzz_ensemble PUBLIC sok3_fuzz_resolved)
target_compile_options(sok3_fuzz_ensemble PRIVATE ${SOK3_C_FLAGS})

# The scene reader, toml++ included: header-only here (Debian's package is a shared library,
# built without coverage), so that libFuzzer sees the TOML parser's branches too.
set(gen ${PROJECT_SOURCE_DIR}/generator)
add_library(sok3_fuzz_scene STATIC ${gen}/scene.cpp ${gen}/escape.cpp ${gen}/resolve.cpp)
target_include_directories(sok3_fuzz_scene PUBLIC ${gen} ${FUZZ_TOML_INCLUDE_DIRS} PRIVATE ${PROJECT_SOURCE_DIR}/apps/sok3)  # scene_limits.h
target_compile_definitions(sok3_fuzz_scene PRIVATE TOML_HEADER_ONLY=1)
target_link_libraries(sok3_fuzz_scene PUBLIC PkgConfig::FUZZ_GINAC sok3_fuzz_runtime)  # sok3/methods.def
target_compile_options(sok3_fuzz_scene PRIVATE ${SOK3_CXX_FLAGS})

foreach(t IN ITEMS fuzz_resolved:sok3_fuzz_resolved fuzz_ensemble:sok3_fuzz_ensemble fuzz_scene:sok3_fuzz_scene+sok3_fuzz_resolved fuzz_value:sok3_fuzz_scene)
  string(REPLACE ":" ";" t ${t})
  list(GET t 0 name)
  list(GET t 1 libs)
  string(REPLACE "+" ";" libs ${libs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c)
    add_executable(${name} ${name}.c)
    target_compile_options(${name} PRIVATE ${SOK3_C_FLAGS})
  else()
    add_executable(${name} ${name}.cpp)
    target_compile_options(${name} PRIVATE ${SOK3_CXX_FLAGS})
  endif()
  target_link_libraries(${name} PRIVATE ${libs})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
