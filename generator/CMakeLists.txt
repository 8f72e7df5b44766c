# sok3gen (C++17, GiNaC + CLN + toml++): scene -> certified kernels. Optional: only
# SOK3_REGENERATE or SOK3_TESTS build it; the default build uses generated/ as checked in.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln tomlplusplus)
add_library(sok3gen_lib STATIC escape.cpp scene.cpp resolve.cpp derive.cpp exact.cpp certify.cpp canon.cpp cprint.cpp audit.cpp emit.cpp)
target_include_directories(sok3gen_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/runtime/include)  # sok3/methods.def
target_include_directories(sok3gen_lib PRIVATE ${PROJECT_SOURCE_DIR}/apps/sok3)  # scene_limits.h
target_link_libraries(sok3gen_lib PUBLIC PkgConfig::GINAC)
target_compile_options(sok3gen_lib PRIVATE ${SOK3_CXX_FLAGS})
add_executable(sok3gen main.cpp)
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")  # LeakSanitizer's defaults (tests/CMakeLists.txt)
  target_sources(sok3gen PRIVATE ${PROJECT_SOURCE_DIR}/tests/sanitizers/lsan_defaults.c)
endif()
target_link_libraries(sok3gen PRIVATE sok3gen_lib)
target_compile_options(sok3gen PRIVATE ${SOK3_CXX_FLAGS})
target_include_directories(sok3gen PRIVATE ${PROJECT_SOURCE_DIR}/apps/sok3)  # stdfds.h
target_compile_definitions(sok3gen PRIVATE SOK3_TEMPLATE_DIR="${PROJECT_SOURCE_DIR}/templates")

# `cmake --build build --target regenerate`: rewrite generated/ from scenes/ and templates/
# (the demo models and scenes are listed once, in CMakeLists.txt).
set(regen_commands "")
foreach(m IN LISTS SOK3_MODELS)
  set(files ${SOK3_MODEL_SCENES_${m}})
  list(TRANSFORM files PREPEND ${PROJECT_SOURCE_DIR}/scenes/)
  list(TRANSFORM files APPEND .toml)
  list(APPEND regen_commands COMMAND sok3gen ${files} -o ${PROJECT_SOURCE_DIR}/generated/${m})
endforeach()
add_custom_target(regenerate ${regen_commands}
  COMMAND sok3gen --parametric -o ${PROJECT_SOURCE_DIR}/generated/parametric
  DEPENDS sok3gen WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "Regenerating generated/ from scenes/ and templates/")
