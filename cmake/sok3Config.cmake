# sok3 CMake package: find_package(sok3 CONFIG REQUIRED)
#   sok3::sok3      libsok3 (static): the runtime and the parametric model, with their headers
#   sok3::cli       the `sok3` command
#   sok3::sok3gen   the generator, when it was built and installed (SOK3_REGENERATE or SOK3_TESTS)
#   sok3_add_scene(<target> <scene.toml> [GENERATED_DIR <dir>])   see sok3Functions.cmake
include("${CMAKE_CURRENT_LIST_DIR}/sok3Targets.cmake")
include("${CMAKE_CURRENT_LIST_DIR}/sok3Functions.cmake")
