# Benchmarks (not tests): tests/bench/run builds and runs them and prints the figures.
find_package(benchmark REQUIRED)
add_executable(quell_plant_bench plant_bench.cpp)
target_link_libraries(quell_plant_bench PRIVATE quell_plant benchmark::benchmark quell_warnings)
