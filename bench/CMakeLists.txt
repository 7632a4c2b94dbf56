find_package(benchmark REQUIRED)
add_executable(dmc_bench_dynamics bench_dynamics.cpp)
target_link_libraries(dmc_bench_dynamics PRIVATE dmc dmc_urdf benchmark::benchmark dmc_warnings)
target_compile_definitions(dmc_bench_dynamics PRIVATE DMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(DMC_BUILD_SIM)
  add_executable(dmc_bench_cosim bench_cosim.cpp heap_counter.cpp)
  target_link_libraries(dmc_bench_cosim PRIVATE dmc_cosim_lib benchmark::benchmark dmc_warnings)
  target_compile_definitions(dmc_bench_cosim PRIVATE DMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

add_executable(dmc_bench_qp bench_qp.cpp)
target_link_libraries(dmc_bench_qp PRIVATE dmc benchmark::benchmark dmc_warnings)

# heap_counter.cpp replaces malloc: the step's allocations are reported (allocations_per_step).
add_executable(dmc_bench_online bench_online.cpp heap_counter.cpp)
target_link_libraries(dmc_bench_online PRIVATE dmc dmc_urdf benchmark::benchmark dmc_warnings)
target_compile_definitions(dmc_bench_online PRIVATE DMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
