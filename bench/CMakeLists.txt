find_package(benchmark REQUIRED)
add_executable(dmc_bench_dynamics bench_dynamics.cpp)
target_link_libraries(dmc_bench_dynamics PRIVATE dmc dmc_urdf benchmark::benchmark dmc_warnings)
target_compile_definitions(dmc_bench_dynamics PRIVATE DMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
