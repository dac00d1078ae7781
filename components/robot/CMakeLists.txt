# The robot's model: the flexible-joint robot's parameters, its drives' stiffness and its
# equations of motion (the paper's eq. 1 to eq. 14) as pure functions (their linearisation is in
# components/analysis). The simulator integrates it (components/plant); the servo's feedforward, TVIST's map and the tip measures use it too,
# as a real controller knows its robot.
add_library(quell_robot src/stiffness.cpp src/params.cpp src/model.cpp)
target_include_directories(quell_robot PUBLIC include)
target_link_libraries(quell_robot PUBLIC Eigen3::Eigen PRIVATE quell_warnings)
quell_assert_no_middleware(quell_robot)

add_executable(quell_robot_test test/stiffness_test.cpp test/model_test.cpp)
target_link_libraries(quell_robot_test PRIVATE quell_robot quell_base quell_test_support quell_warnings)
gtest_discover_tests(quell_robot_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
