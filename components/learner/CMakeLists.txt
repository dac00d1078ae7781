# The learner. quell_learner: residual-vibration measures, identification, LIST and MLIST (pure
# library); quell_launch: the application that runs a launch's campaign (the Trials, learning.db,
# summary.json, the launch configuration, progress); and the node.
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(NLopt REQUIRED)
find_library(FFTW3_LIBRARY fftw3 REQUIRED)
find_path(FFTW3_INCLUDE_DIR fftw3.h REQUIRED)
add_library(quell_learner src/filter.cpp src/measures.cpp src/identify.cpp src/list.cpp src/mlist.cpp)
target_include_directories(quell_learner PUBLIC include PRIVATE ${FFTW3_INCLUDE_DIR})
target_link_libraries(quell_learner PUBLIC Eigen3::Eigen quell_impulses PRIVATE ${FFTW3_LIBRARY} NLopt::nlopt quell_warnings)
quell_assert_no_middleware(quell_learner)

add_library(quell_launch src/campaign.cpp src/learning_db.cpp src/launch_run.cpp src/output.cpp src/launch_config.cpp
                         src/progress.cpp)
target_link_libraries(quell_launch PUBLIC quell_learner quell_dds quell_topics quell_base quell_shaper quell_impulses
                                          quell_motion quell_servo quell_plant quell_accel CLI11::CLI11
                                          nlohmann_json::nlohmann_json SQLite::SQLite3 PRIVATE quell_warnings)

add_executable(quell_learner_test test/filter_test.cpp test/measures_test.cpp test/list_test.cpp
                                  test/launch_config_test.cpp test/progress_test.cpp
                                  test/output_test.cpp test/mlist_test.cpp)
target_link_libraries(quell_learner_test PRIVATE quell_launch quell_test_support quell_warnings)
target_compile_definitions(quell_learner_test PRIVATE QUELL_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/deploy/default.toml")
gtest_discover_tests(quell_learner_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

add_executable(quell-learner node/learner_node.cpp)
target_compile_definitions(quell-learner PRIVATE QUELL_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/deploy/default.toml")
target_link_libraries(quell-learner PRIVATE quell_launch quell_dds quell_warnings)
