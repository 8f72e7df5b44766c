# sok3gen (C++17, GiNaC + CLN + toml++): scene -> certified kernels. Optional: only
# SOK3_REGENERATE or SOK3_TESTS build it; the default build uses generated/ as checked in.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln tomlplusplus)
add_library(sok3gen_lib STATIC scene.cpp resolve.cpp derive.cpp certify.cpp canon.cpp cprint.cpp audit.cpp emit.cpp)
target_include_directories(sok3gen_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/runtime/include)  # sok3/methods.def
target_link_libraries(sok3gen_lib PUBLIC PkgConfig::GINAC)
target_compile_options(sok3gen_lib PRIVATE ${SOK3_CXX_FLAGS})
add_executable(sok3gen main.cpp)
target_link_libraries(sok3gen PRIVATE sok3gen_lib)
target_compile_options(sok3gen PRIVATE ${SOK3_CXX_FLAGS})
target_compile_definitions(sok3gen PRIVATE SOK3_TEMPLATE_DIR="${PROJECT_SOURCE_DIR}/templates")

# `cmake --build build --target regenerate`: rewrite generated/ from scenes/ and templates/
# (the demo scenes are listed once, in apps/sok3/CMakeLists.txt).
set(regen_commands "")
foreach(s IN LISTS SOK3_SCENES)
  list(APPEND regen_commands COMMAND sok3gen ${PROJECT_SOURCE_DIR}/scenes/${s}.toml -o ${PROJECT_SOURCE_DIR}/generated/${s})
endforeach()
add_custom_target(regenerate ${regen_commands}
  COMMAND sok3gen --parametric -o ${PROJECT_SOURCE_DIR}/generated/parametric
  DEPENDS sok3gen WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "Regenerating generated/ from scenes/ and templates/")
