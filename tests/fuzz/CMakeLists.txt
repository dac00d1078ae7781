# libFuzzer targets (the debug preset: clang, ASan, UBSan), run for a bounded time by ctest
# (label fuzz, under two minutes together). Seeds: tests/fuzz/corpus/* and the shipped deploy/
# files; what a run finds new goes to the build tree, never into the sources.
# libFuzzer's coverage (-fsanitize=fuzzer-no-link) only in the code the fuzzers explore: the
# loaders, the TOML reader, the validators, the tick rule and the recordings' reader. Everywhere (the plant, the DDS
# layer) it made the whole sanitized suite about a quarter slower (comparison tracing).
set(quell_fuzzed_sources
  components/base/src/config.cpp components/dds/src/validate.cpp components/dds/src/tick_sequence.cpp
  components/plant/src/config.cpp components/robot/src/params.cpp components/accel/src/config.cpp
  components/motion/src/trajectory.cpp components/motion/src/trajectory_file.cpp components/shaper/src/shaper_file.cpp
  components/app/src/recording.cpp)
foreach(source ${quell_fuzzed_sources})
  get_filename_component(directory ${PROJECT_SOURCE_DIR}/${source} DIRECTORY)
  get_filename_component(directory ${directory} DIRECTORY)  # the component's folder
  set_source_files_properties(${PROJECT_SOURCE_DIR}/${source} DIRECTORY ${directory}
                              PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endforeach()

add_executable(config_fuzzer config_fuzzer.cpp)
target_link_libraries(config_fuzzer PRIVATE quell_plant quell_accel quell_motion quell_impulses quell_dds quell_warnings)
add_executable(sample_fuzzer sample_fuzzer.cpp)
target_link_libraries(sample_fuzzer PRIVATE quell_dds quell_warnings)
add_executable(recording_fuzzer recording_fuzzer.cpp)
target_link_libraries(recording_fuzzer PRIVATE quell_app quell_warnings)
foreach(fuzzer config_fuzzer sample_fuzzer recording_fuzzer)
  target_compile_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(quell_fuzzers DEPENDS config_fuzzer sample_fuzzer recording_fuzzer)

set(QUELL_FUZZ_SECONDS 25 CACHE STRING "How long ctest runs each fuzzer [s]")
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
function(fuzz_test name fuzzer)
  set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
  file(MAKE_DIRECTORY ${found})
  # -timeout: one input taking over 5 s is a finding (a hang); -rss_limit_mb: so is 1 GB.
  add_test(NAME ${name} COMMAND ${fuzzer} -max_total_time=${QUELL_FUZZ_SECONDS} -timeout=5 -rss_limit_mb=1024
                                -print_final_stats=1 ${found} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()
fuzz_test(Fuzz.ConfigAndTrajectoryFiles $<TARGET_FILE:config_fuzzer> ${corpus}/config ${PROJECT_SOURCE_DIR}/deploy)
fuzz_test(Fuzz.TopicSamplesAndTheTickRule $<TARGET_FILE:sample_fuzzer> ${corpus}/sample)
fuzz_test(Fuzz.Recordings $<TARGET_FILE:recording_fuzzer> ${corpus}/recording)
