# The executables (docs/architecture.md "Rooms"): quell-launch, quell-learn, the learner's node
# and the single-process chain, each a short main over the application (components/app).
# The commands are where users, scripts and docs find them: build/PRESET/deploy/quell-launch and
# quell-learn, and the learner's node beside the other nodes, build/PRESET/components/learner/
# (components/NAME/quell-NAME; resources.cpp tells the build tree from an install by them).

# The chain in one process (--deployment single), shared by the launcher and the studies.
add_library(quell_direct STATIC single-process/direct.cpp)
target_include_directories(quell_direct PUBLIC single-process)
target_link_libraries(quell_direct PUBLIC quell_trial_shaper quell_servo quell_accel quell_plant quell_topics PRIVATE quell_warnings)

# The launcher: runs a launch in one process or as five supervised processes.
add_executable(quell-launch quell-launch/main.cpp quell-launch/processes.cpp quell-launch/report.cpp
                            quell-launch/netns.cpp)
# The nodes' files in the build tree (installed: beside quell-launch; quell/app/resources.hpp).
target_compile_definitions(quell-launch PRIVATE
  QUELL_REPORT_SCRIPT="${PROJECT_BINARY_DIR}/deploy/quell-report"
  QUELL_PLANT_BIN="$<TARGET_FILE:quell-plant>"
  QUELL_SERVO_BIN="$<TARGET_FILE:quell-servo>"
  QUELL_SHAPER_BIN="$<TARGET_FILE:quell-shaper>"
  QUELL_ACCEL_BIN="$<TARGET_FILE:quell-accel>"
  QUELL_LEARNER_BIN="$<TARGET_FILE:quell-learner>")
target_link_libraries(quell-launch PRIVATE quell_direct quell_app quell_trial_topic quell_servo quell_accel quell_analysis quell_plant
                      quell_dds CLI11::CLI11 quell_warnings)
add_dependencies(quell-launch quell-plant quell-servo quell-shaper quell-accel quell-learner)

# quell-learn: the learner on recordings made outside Quell (components/app/src/offline.cpp).
add_executable(quell-learn quell-learn/main.cpp)
target_link_libraries(quell-learn PRIVATE quell_app CLI11::CLI11 quell_warnings)
# It talks to no DDS participant: it links no middleware either.
quell_assert_no_middleware(quell-learn)

set_target_properties(quell-launch quell-learn PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/deploy)

# The learner's node: a launch's trials over DDS (the five-process deployment).
add_executable(quell-learner quell-learner/main.cpp)
target_link_libraries(quell-learner PRIVATE quell_app quell_trial_topic quell_dds quell_warnings)
set_target_properties(quell-learner PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/components/learner)

# The report (apps/quell-report, Python): its launcher beside quell-launch in the build tree,
# running the sources in place; the installed one is made by cmake/QuellInstall.cmake.
set(QUELL_REPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/quell-report)
configure_file(quell-report/quell-report.in ${PROJECT_BINARY_DIR}/deploy/quell-report @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
