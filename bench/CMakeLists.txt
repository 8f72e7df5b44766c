# Benchmarks: print measured figures (medians of repeated batches); never tests.
# sok3_bench_harness: batch timing and the benchmarks' command line, shared with `sok3 paper`.
add_library(sok3_bench_harness STATIC harness.c)
target_include_directories(sok3_bench_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(sok3_bench_harness PRIVATE ${SOK3_C_FLAGS})
target_link_libraries(sok3_bench_harness PUBLIC m)
add_executable(bench_steppers bench_steppers.c)
target_compile_options(bench_steppers PRIVATE ${SOK3_C_FLAGS})
target_link_libraries(bench_steppers PRIVATE sok3_bench_harness sok3_scenes sok3 m)
add_executable(bench_attitude bench_attitude.c)
target_compile_options(bench_attitude PRIVATE ${SOK3_C_FLAGS})
target_link_libraries(bench_attitude PRIVATE sok3_paper sok3_bench_harness sok3_scenes sok3 m)  # table1.h
add_executable(bench_floor bench_floor.c)
target_compile_options(bench_floor PRIVATE -Wall -Wextra -Wpedantic ${SOK3_WERROR} ${SOK3_RUNTIME_FP_FLAGS})
target_include_directories(bench_floor PRIVATE ${PROJECT_SOURCE_DIR}/runtime/include)
find_package(Threads)  # the floor on every CPU at once (bench_floor.c); without it, on one
if(Threads_FOUND)
  target_link_libraries(bench_floor PRIVATE Threads::Threads)
  target_compile_definitions(bench_floor PRIVATE SOK3_BENCH_THREADS)
endif()
target_link_libraries(bench_floor PRIVATE m)
if(TARGET sok3ref)
  # `cmake --build build --target bench`: the 40-digit reference, then the figures.
  add_custom_target(bench
    COMMAND sok3ref ${PROJECT_SOURCE_DIR}/scenes/paper_s4.toml --dt 1/8 --t-end 30 > ${CMAKE_BINARY_DIR}/paper_s4_reference.csv
    COMMAND bench_steppers --reference ${CMAKE_BINARY_DIR}/paper_s4_reference.csv
    COMMAND bench_attitude --reference ${CMAKE_BINARY_DIR}/paper_s4_reference.csv
    COMMAND bench_floor
    DEPENDS sok3ref bench_steppers bench_attitude bench_floor USES_TERMINAL)
endif()
# `cmake --build build --target bench_ensemble`: sok3 ensemble's integration time for one and two
# threads (and mpirun -np 2 when built with MPI), the cost per sample-step and the projections
# (bench/bench_ensemble.sh; run it by hand with --million for the whole 10^6-sample run).
find_package(MPI COMPONENTS C QUIET)  # as apps/sok3 finds it: whether sok3 runs under mpirun
if(MPI_C_FOUND)
  set(sok3_bench_mpi 1)
else()
  set(sok3_bench_mpi 0)
endif()
add_custom_target(bench_ensemble
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_ensemble.sh $<TARGET_FILE:sok3_cli> ${PROJECT_SOURCE_DIR} ${sok3_bench_mpi}
  DEPENDS sok3_cli USES_TERMINAL)
