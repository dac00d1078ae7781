# The tip accelerometer emulator (pure library) and its node.
add_library(quell_accel src/accelerometer.cpp src/config.cpp)
target_include_directories(quell_accel PUBLIC include)
target_link_libraries(quell_accel PUBLIC Eigen3::Eigen quell_base PRIVATE quell_warnings)
quell_assert_no_middleware(quell_accel)

add_executable(quell_accel_test test/accelerometer_test.cpp test/config_test.cpp)
target_compile_definitions(quell_accel_test PRIVATE QUELL_ACCEL_TOML="${PROJECT_SOURCE_DIR}/deploy/accel.toml")
target_link_libraries(quell_accel_test PRIVATE quell_accel quell_test_support quell_warnings)
gtest_discover_tests(quell_accel_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

add_executable(quell-accel node/accel_node.cpp)
target_link_libraries(quell-accel PRIVATE quell_accel quell_dds quell_warnings)
