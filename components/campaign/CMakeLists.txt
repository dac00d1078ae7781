# The campaign core (docs/architecture.md "Rooms"): the baseline, the modes, LIST's and MLIST's
# trials, asked for and told (next/observe), on the learner's core. It links no middleware,
# database or JSON and does no file I/O (checked at configuration: quell_assert_campaign_core).
add_library(quell_campaign src/campaign.cpp src/modes.cpp src/mode_runs.cpp)
target_include_directories(quell_campaign PUBLIC include)
target_link_libraries(quell_campaign PUBLIC quell_learner quell_motion quell_robot quell_servo quell_analysis
                                            quell_impulses quell_base PRIVATE quell_warnings)
quell_assert_campaign_core(quell_campaign)

add_executable(quell_campaign_test test/campaign_test.cpp)
target_link_libraries(quell_campaign_test PRIVATE quell_campaign quell_test_support quell_warnings)
gtest_discover_tests(quell_campaign_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
