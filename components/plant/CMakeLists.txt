# The plant: the flexible-joint robot model (paper eqs. 1-14) and its CVODE integration.
add_library(quell_plant
  src/stiffness.cpp
  src/params.cpp
  src/model.cpp
  src/analysis.cpp
  src/integrator.cpp)
target_include_directories(quell_plant PUBLIC include)
target_link_libraries(quell_plant PUBLIC Eigen3::Eigen PRIVATE SUNDIALS::cvode_shared quell_warnings)

add_executable(quell_plant_test
  test/stiffness_test.cpp
  test/model_test.cpp
  test/integrator_test.cpp
  test/tuning_test.cpp)
target_link_libraries(quell_plant_test PRIVATE quell_plant quell_test_support quell_warnings)
gtest_discover_tests(quell_plant_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
