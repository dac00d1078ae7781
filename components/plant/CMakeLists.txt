# The plant: the simulator that integrates the robot's model (components/robot) with CVODE, the
# plant's configuration file, and its node.
add_library(quell_plant
  src/integrator.cpp
  src/simulation.cpp
  src/config.cpp)
target_include_directories(quell_plant PUBLIC include)
target_link_libraries(quell_plant PUBLIC quell_robot Eigen3::Eigen quell_base PRIVATE SUNDIALS::cvode_shared quell_warnings)
quell_assert_no_middleware(quell_plant)

add_executable(quell_plant_test
  test/integrator_test.cpp
  test/tuning_test.cpp
  test/config_test.cpp)
target_compile_definitions(quell_plant_test PRIVATE QUELL_PLANT_TOML="${PROJECT_SOURCE_DIR}/deploy/plant.toml")
target_link_libraries(quell_plant_test PRIVATE quell_plant quell_test_support quell_warnings)
gtest_discover_tests(quell_plant_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

add_executable(quell-plant node/plant_node.cpp)
target_link_libraries(quell-plant PRIVATE quell_plant quell_dds quell_warnings)

# Integration: the node against a torque source over DDS.
add_executable(plant_driver test/plant_driver.cpp)
target_link_libraries(plant_driver PRIVATE quell_plant quell_dds quell_warnings)
add_executable(quell_plant_node_test test/plant_node_test.cpp)
target_link_libraries(quell_plant_node_test PRIVATE quell_plant quell_dds quell_test_support quell_warnings)
add_dependencies(quell_plant_node_test quell-plant plant_driver)
gtest_discover_tests(quell_plant_node_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration TIMEOUT 300)
