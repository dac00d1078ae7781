# The shaper. quell_impulses: the input shapers' impulses and a trajectory shaped by them
# (pure; TVIST's frequency map is in components/analysis); quell_trial_shaper (in node/, beside the node it serves): what the shaper process computes per
# Trial, which it reads as the IDL's type; and the node.
add_library(quell_impulses src/impulses.cpp src/shaped_reference.cpp src/shaper_file.cpp)
target_include_directories(quell_impulses PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(quell_impulses PUBLIC quell_motion quell_base PRIVATE quell_warnings)
quell_assert_no_middleware(quell_impulses)

add_library(quell_trial_shaper node/trial_shaper.cpp)
target_include_directories(quell_trial_shaper PUBLIC node)
target_link_libraries(quell_trial_shaper PUBLIC quell_analysis quell_impulses quell_motion quell_robot quell_topics PRIVATE quell_warnings)

add_executable(quell_shaper_test
  test/impulses_test.cpp
  test/shaped_reference_test.cpp
  test/shaper_file_test.cpp)
target_link_libraries(quell_shaper_test PRIVATE quell_impulses quell_test_support quell_warnings)
gtest_discover_tests(quell_shaper_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

add_executable(quell-shaper node/shaper_node.cpp)
target_link_libraries(quell-shaper PRIVATE quell_trial_shaper quell_servo quell_plant quell_dds quell_warnings)
