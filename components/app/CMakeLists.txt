# The application on top of every room: quell_app runs a launch's campaign (learning.db,
# summary.json, the launch configuration, progress, quell-learn's state) on the campaign core and
# links no DDS; quell_trial_topic puts the campaign's trials on the topics, and the learner
# process's node serves them over DDS.
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
add_library(quell_app src/atomic_file.cpp src/folder_lock.cpp src/learning_db.cpp src/resolved_launch.cpp src/parameters.cpp src/launch_run.cpp src/output.cpp src/launch_config.cpp
                         src/offline.cpp src/progress.cpp src/recording.cpp src/resources.cpp)
target_include_directories(quell_app PUBLIC include)
# resources.cpp: the build tree's layout, and the installed one's (the top level's, from bin).
target_compile_definitions(quell_app PRIVATE QUELL_BUILD_ROOT="${PROJECT_BINARY_DIR}"
                           QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy" QUELL_INSTALL_DATA_FROM_BIN="${QUELL_DATA_FROM_BIN}"
                           QUELL_INSTALL_NODES_FROM_BIN="${QUELL_NODES_FROM_BIN}")
target_link_libraries(quell_app PUBLIC quell_campaign quell_base quell_command_line quell_impulses quell_motion quell_servo
                                          quell_robot quell_plant quell_accel CLI11::CLI11
                                          nlohmann_json::nlohmann_json SQLite::SQLite3 PRIVATE quell_version quell_warnings)

# The edge where the campaign's trials and records meet the topics (trial_topic.hpp).
add_library(quell_trial_topic src/trial_topic.cpp)
target_include_directories(quell_trial_topic PUBLIC include)
target_link_libraries(quell_trial_topic PUBLIC quell_campaign quell_topics quell_dds PRIVATE quell_warnings)

add_executable(quell_app_test test/launch_config_test.cpp test/progress_test.cpp test/output_test.cpp
                                 test/offline_test.cpp)
target_link_libraries(quell_app_test PRIVATE quell_app quell_trial_topic quell_test_support quell_warnings)
target_compile_definitions(quell_app_test PRIVATE QUELL_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/deploy/default.toml")
gtest_discover_tests(quell_app_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
