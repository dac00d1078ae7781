# Multi-process tests of the DDS layer and the cycle handshake.
add_executable(lockstep_peer lockstep_peer.cpp)
target_link_libraries(lockstep_peer PRIVATE quell_dds CLI11::CLI11 quell_warnings)

add_executable(lockstep_test lockstep_test.cpp)
target_link_libraries(lockstep_test PRIVATE quell_dds quell_test_support quell_warnings)
add_dependencies(lockstep_test lockstep_peer)
gtest_discover_tests(lockstep_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 300)

# End to end: the launcher with the real components.
find_package(nlohmann_json 3 REQUIRED)
add_executable(launch_test launch_test.cpp)
target_link_libraries(launch_test PRIVATE quell_test_support nlohmann_json::nlohmann_json quell_warnings)
target_compile_definitions(launch_test PRIVATE
  QUELL_LAUNCH_BIN="$<TARGET_FILE:quell-launch>"
  QUELL_LEARN_BIN="$<TARGET_FILE:quell-learn>"
  QUELL_REPORT_BIN="${PROJECT_BINARY_DIR}/deploy/quell-report"
  QUELL_NODE_BINS="$<TARGET_FILE:quell-plant>,$<TARGET_FILE:quell-servo>,$<TARGET_FILE:quell-shaper>,$<TARGET_FILE:quell-accel>,$<TARGET_FILE:quell-learner>"
  QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  QUELL_CHECK_M_PY="${CMAKE_CURRENT_SOURCE_DIR}/check_m.py"
  $<$<BOOL:${QUELL_SANITIZE}>:QUELL_SANITIZED>)
add_dependencies(launch_test quell-launch quell-learn)
gtest_discover_tests(launch_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 600)

# LIST end to end: learning, learning.db, resume.
find_package(SQLite3 REQUIRED)
add_executable(list_test list_test.cpp)
target_link_libraries(list_test PRIVATE quell_test_support quell_dds nlohmann_json::nlohmann_json SQLite::SQLite3 quell_warnings)
target_compile_definitions(list_test PRIVATE
  QUELL_LAUNCH_BIN="$<TARGET_FILE:quell-launch>"
  QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(list_test quell-launch)
gtest_discover_tests(list_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 600)

# The report: plots and report.md after a launch, the report command redraws them.
add_executable(report_test report_test.cpp)
target_link_libraries(report_test PRIVATE quell_test_support nlohmann_json::nlohmann_json quell_warnings)
target_compile_definitions(report_test PRIVATE
  QUELL_LAUNCH_BIN="$<TARGET_FILE:quell-launch>"
  QUELL_REPORT_BIN="${PROJECT_BINARY_DIR}/deploy/quell-report"
  QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(report_test quell-launch)
gtest_discover_tests(report_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 300)

# A full disk: the launch fails naming the cause, leaves no temporary file, and resumes bit-equal.
add_test(NAME Faults.AFullDiskFailsCleanlyAndResumesBitEqualOnceFreed
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/disk_full_check $<TARGET_FILE:quell-launch>
                 ${CMAKE_CURRENT_BINARY_DIR}/test-output/disk-full)
set_tests_properties(Faults.AFullDiskFailsCleanlyAndResumesBitEqualOnceFreed PROPERTIES LABELS integration TIMEOUT 300
                     SKIP_RETURN_CODE 77)

# Faults survived: kill -9 and resume, SIGSTOP, robots sharing a domain.
add_executable(fault_test fault_test.cpp)
target_link_libraries(fault_test PRIVATE quell_test_support nlohmann_json::nlohmann_json SQLite::SQLite3 quell_warnings)
target_compile_definitions(fault_test PRIVATE
  QUELL_LAUNCH_BIN="$<TARGET_FILE:quell-launch>"
  QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  $<$<BOOL:${QUELL_SANITIZE}>:QUELL_SANITIZED>)
add_dependencies(fault_test quell-launch topic_injector)
# Alone: 40 processes of 8 robots would starve the tests running beside them.
gtest_discover_tests(fault_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 900 RUN_SERIAL TRUE)

# Topic data from outside: bad samples and an impossible Trial written into a launch.
add_executable(topic_injector topic_injector.cpp)
target_link_libraries(topic_injector PRIVATE quell_dds CLI11::CLI11 quell_warnings)
add_executable(topic_input_test topic_input_test.cpp)
target_link_libraries(topic_input_test PRIVATE quell_test_support nlohmann_json::nlohmann_json quell_warnings)
target_compile_definitions(topic_input_test PRIVATE
  QUELL_LAUNCH_BIN="$<TARGET_FILE:quell-launch>"
  QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(topic_input_test quell-launch topic_injector)
gtest_discover_tests(topic_input_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 300)

# DDS Security: --secure, credentials, intruders, the wire (tshark: tests/run's packages).
find_program(TSHARK tshark)
if(NOT TSHARK AND QUELL_ALL_TESTS)
  message(FATAL_ERROR "security_test needs tshark: tools/ensure-packages test installs it")
elseif(NOT TSHARK)
  message(STATUS "security_test left out (tshark missing: tools/ensure-packages test installs it)")
else()
  add_executable(security_test security_test.cpp)
  target_link_libraries(security_test PRIVATE quell_test_support nlohmann_json::nlohmann_json quell_warnings)
  target_compile_definitions(security_test PRIVATE
    QUELL_LAUNCH_BIN="$<TARGET_FILE:quell-launch>"
    QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
    QUELL_TSHARK_BIN="${TSHARK}")
  add_dependencies(security_test quell-launch topic_injector)
  gtest_discover_tests(security_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 300)
endif()

# MLIST end to end: its targets, deployments, TrialResult, resume.
add_executable(mlist_test mlist_test.cpp)
target_link_libraries(mlist_test PRIVATE quell_test_support quell_dds nlohmann_json::nlohmann_json SQLite::SQLite3 quell_warnings)
target_compile_definitions(mlist_test PRIVATE
  QUELL_LAUNCH_BIN="$<TARGET_FILE:quell-launch>"
  QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(mlist_test quell-launch)
gtest_discover_tests(mlist_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 600)

# quell-learn end to end: a launch's CSVs give its shapers; bad recordings refused.
add_executable(learn_test learn_test.cpp)
target_link_libraries(learn_test PRIVATE quell_test_support nlohmann_json::nlohmann_json quell_warnings)
target_compile_definitions(learn_test PRIVATE
  QUELL_LAUNCH_BIN="$<TARGET_FILE:quell-launch>"
  QUELL_LEARN_BIN="$<TARGET_FILE:quell-learn>"
  QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
add_dependencies(learn_test quell-launch quell-learn)
gtest_discover_tests(learn_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration TIMEOUT 600)

# Random moves in both deployments with every mode; a mode's runs independent of the others.
add_executable(moves_test moves_test.cpp)
target_link_libraries(moves_test PRIVATE quell_test_support quell_motion nlohmann_json::nlohmann_json quell_warnings)
target_compile_definitions(moves_test PRIVATE
  QUELL_LAUNCH_BIN="$<TARGET_FILE:quell-launch>"
  QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  $<$<BOOL:${QUELL_SANITIZE}>:QUELL_SANITIZED>)
add_dependencies(moves_test quell-launch)
gtest_discover_tests(moves_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 900)
