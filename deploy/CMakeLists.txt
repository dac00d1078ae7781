# The chain in one process (--deployment single), shared by the launcher and the studies.
add_library(quell_direct STATIC launcher/direct.cpp)
target_include_directories(quell_direct PUBLIC launcher)
target_link_libraries(quell_direct PUBLIC quell_trial_shaper quell_servo quell_accel quell_plant quell_topics PRIVATE quell_warnings)

# The launcher: runs a launch in one process or as five supervised processes.
add_executable(quell-launch launcher/main.cpp launcher/processes.cpp launcher/report.cpp
                            launcher/netns.cpp launcher/folder_lock.cpp)
# The nodes' files in the build tree (installed: beside quell-launch; quell/launch/resources.hpp).
target_compile_definitions(quell-launch PRIVATE
  QUELL_REPORT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/report"
  QUELL_PLANT_BIN="$<TARGET_FILE:quell-plant>"
  QUELL_SERVO_BIN="$<TARGET_FILE:quell-servo>"
  QUELL_SHAPER_BIN="$<TARGET_FILE:quell-shaper>"
  QUELL_ACCEL_BIN="$<TARGET_FILE:quell-accel>"
  QUELL_LEARNER_BIN="$<TARGET_FILE:quell-learner>")
target_link_libraries(quell-launch PRIVATE quell_direct quell_launch quell_trial_topic quell_servo quell_accel quell_analysis quell_plant
                      quell_dds CLI11::CLI11 quell_warnings)
add_dependencies(quell-launch quell-plant quell-servo quell-shaper quell-accel quell-learner)

# quell-learn: the learner on recordings made outside Quell (components/launch/src/offline.cpp).
add_executable(quell-learn launcher/learn.cpp launcher/folder_lock.cpp)
target_link_libraries(quell-learn PRIVATE quell_launch CLI11::CLI11 quell_warnings)
# It talks to no DDS participant: it links no middleware either.
quell_assert_no_middleware(quell-learn)
