# Multi-process tests of the DDS layer and the cycle handshake.
add_executable(lockstep_peer lockstep_peer.cpp)
target_link_libraries(lockstep_peer PRIVATE quell_common CLI11::CLI11 quell_warnings)

add_executable(lockstep_test lockstep_test.cpp)
target_link_libraries(lockstep_test PRIVATE quell_common quell_test_support quell_warnings)
add_dependencies(lockstep_test lockstep_peer)
gtest_discover_tests(lockstep_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration TIMEOUT 300)
