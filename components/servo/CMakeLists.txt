# The servo: P position / PI velocity cascade per axis (pure library; its linearised closed loop
# is in components/analysis), its node.
add_library(quell_servo src/servo.cpp src/params.cpp src/config.cpp)
target_include_directories(quell_servo PUBLIC include)
target_link_libraries(quell_servo PUBLIC quell_robot quell_motion quell_base PRIVATE quell_warnings)
quell_assert_no_middleware(quell_servo)

# closed_loop: servo and plant composed tick by tick, for the tests only.
add_executable(quell_servo_test test/servo_test.cpp test/config_test.cpp test/closed_loop.cpp)
target_compile_definitions(quell_servo_test PRIVATE QUELL_SERVO_TOML="${PROJECT_SOURCE_DIR}/deploy/servo.toml")
target_link_libraries(quell_servo_test PRIVATE quell_servo quell_plant quell_test_support quell_warnings)
gtest_discover_tests(quell_servo_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

add_executable(quell-servo node/servo_node.cpp)
target_link_libraries(quell-servo PRIVATE quell_servo quell_plant quell_dds quell_warnings)
