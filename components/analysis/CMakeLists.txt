# The linearised analysis: the robot's modes and its zero-order-hold discretisation, the servo's
# closed loop built on them (poles: stability, margin, the residual modes) and TVIST's frequency
# map built on that (pure). Its tests hold the linearisation against the model and the
# simulator.
add_library(quell_analysis src/modes.cpp src/closed_loop.cpp src/frequency_map.cpp)
target_include_directories(quell_analysis PUBLIC include)
target_link_libraries(quell_analysis PUBLIC quell_servo quell_robot Eigen3::Eigen PRIVATE quell_warnings)
quell_assert_no_middleware(quell_analysis)

add_executable(quell_analysis_test test/modes_test.cpp test/closed_loop_test.cpp test/frequency_map_test.cpp)
target_link_libraries(quell_analysis_test PRIVATE quell_analysis quell_plant quell_motion quell_base quell_test_support quell_warnings)
gtest_discover_tests(quell_analysis_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
