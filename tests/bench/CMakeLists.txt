# Benchmarks (not tests): tests/bench/run builds and runs them and prints the figures.
find_package(benchmark REQUIRED)
add_executable(quell_plant_bench plant_bench.cpp)
target_link_libraries(quell_plant_bench PRIVATE quell_plant quell_analysis benchmark::benchmark quell_warnings)

# A study: the plant's modes over poses and payloads (docs/model.md).
add_executable(quell_frequency_map frequency_map.cpp)
target_link_libraries(quell_frequency_map PRIVATE quell_analysis quell_base quell_warnings)

# A study: the lowest M any per-axis two-impulse shaper reaches on a launch configuration.
add_executable(quell_shaper_floor shaper_floor.cpp)
target_compile_definitions(quell_shaper_floor PRIVATE QUELL_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/deploy/default.toml")
target_link_libraries(quell_shaper_floor PRIVATE quell_direct quell_app quell_trial_topic CLI11::CLI11 quell_warnings)

# The other hot paths: shaper tick, band-pass, LIST update.
add_executable(quell_hot_paths_bench hot_paths_bench.cpp)
target_link_libraries(quell_hot_paths_bench PRIVATE quell_app quell_analysis benchmark::benchmark quell_warnings)

# Round trip of Quell's DDS layer between two processes (tests/bench/bench.py runs it).
add_executable(quell_rtt_bench rtt.cpp)
target_link_libraries(quell_rtt_bench PRIVATE quell_dds CLI11::CLI11 quell_warnings)

# A launch's trials in one process, the plant's integration timed apart: figure (b).
add_executable(quell_chain_bench chain.cpp)
target_compile_definitions(quell_chain_bench PRIVATE QUELL_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/deploy/default.toml")
target_link_libraries(quell_chain_bench PRIVATE quell_direct quell_app quell_trial_topic CLI11::CLI11 quell_warnings)

# A study: the lowest M any FIR of MLIST's family reaches on a launch configuration.
find_package(NLopt REQUIRED)
add_executable(quell_fir_floor fir_floor.cpp)
target_compile_definitions(quell_fir_floor PRIVATE QUELL_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/deploy/default.toml")
target_link_libraries(quell_fir_floor PRIVATE quell_direct quell_app quell_trial_topic CLI11::CLI11 NLopt::nlopt quell_warnings)

find_package(nlohmann_json 3 REQUIRED)
add_executable(quell_trial_server trial_server.cpp)
target_compile_definitions(quell_trial_server PRIVATE QUELL_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/deploy/default.toml")
target_link_libraries(quell_trial_server PRIVATE quell_direct quell_app quell_trial_topic CLI11::CLI11 nlohmann_json::nlohmann_json quell_warnings)

# The random-move benchmark's moves (tests/bench/random_moves.py).
add_executable(quell_random_move random_move.cpp)
target_link_libraries(quell_random_move PRIVATE quell_motion CLI11::CLI11 nlohmann_json::nlohmann_json quell_warnings)
