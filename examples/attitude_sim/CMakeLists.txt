# An application built out of tree against an installed sok3:
#   cmake -S examples/attitude_sim -B build-sim -DCMAKE_PREFIX_PATH=<sok3 prefix>
#   cmake --build build-sim && ./build-sim/attitude_sim attitude.csv
cmake_minimum_required(VERSION 3.20)
project(attitude_sim LANGUAGES C)

find_package(sok3 0.1 CONFIG REQUIRED)

add_executable(attitude_sim main.c)
target_compile_options(attitude_sim PRIVATE -Wall -Wextra -ffp-contract=off)
# Generates build-sim/sok3_scenes/spacecraft/sok3_spacecraft.{h,c} with sok3gen (again whenever
# spacecraft.toml changes) and compiles them into attitude_sim. On a machine without GiNaC, point
# SPACECRAFT_GENERATED_DIR at a folder sok3gen wrote elsewhere (sok3_add_scene ... GENERATED_DIR).
set(SPACECRAFT_GENERATED_DIR "" CACHE PATH "pre-generated kernels of spacecraft.toml (empty: run sok3gen)")
if(SPACECRAFT_GENERATED_DIR)
  sok3_add_scene(attitude_sim spacecraft.toml GENERATED_DIR ${SPACECRAFT_GENERATED_DIR})
else()
  sok3_add_scene(attitude_sim spacecraft.toml)
endif()
