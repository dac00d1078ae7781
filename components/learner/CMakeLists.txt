# The learner: residual-vibration measures, identification and LIST (pure library), its node.
add_library(quell_learner src/filter.cpp)
target_include_directories(quell_learner PUBLIC include)
target_link_libraries(quell_learner PUBLIC Eigen3::Eigen PRIVATE quell_warnings)

add_executable(quell_learner_test test/filter_test.cpp)
target_link_libraries(quell_learner_test PRIVATE quell_learner quell_test_support quell_warnings)
gtest_discover_tests(quell_learner_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
