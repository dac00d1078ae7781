# The motion: reference trajectories in joint space (paper section 4.1) and the trajectory
# files users write. Pure: the servo, the shaper and the learner read it.
add_library(quell_motion src/trajectory.cpp src/trajectory_file.cpp src/random_move.cpp)
target_include_directories(quell_motion PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(quell_motion PUBLIC Eigen3::Eigen quell_base PRIVATE quell_warnings)
quell_assert_no_middleware(quell_motion)

add_executable(quell_motion_test test/trajectory_test.cpp test/random_move_test.cpp)
target_link_libraries(quell_motion_test PRIVATE quell_motion quell_test_support quell_warnings)
gtest_discover_tests(quell_motion_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
