# The learner's core: residual-vibration measures, identification, LIST and MLIST (a pure
# library, its tests beside it). The application that runs a launch on it is components/app.
find_package(NLopt REQUIRED)
find_library(FFTW3_LIBRARY fftw3 REQUIRED)
find_path(FFTW3_INCLUDE_DIR fftw3.h REQUIRED)
add_library(quell_learner src/filter.cpp src/measures.cpp src/identify.cpp src/list.cpp src/list_trials.cpp src/mlist.cpp)
target_include_directories(quell_learner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include> PRIVATE ${FFTW3_INCLUDE_DIR})
target_link_libraries(quell_learner PUBLIC Eigen3::Eigen quell_impulses PRIVATE ${FFTW3_LIBRARY} NLopt::nlopt quell_warnings)
quell_assert_no_middleware(quell_learner)

add_executable(quell_learner_test test/filter_test.cpp test/measures_test.cpp test/list_test.cpp test/list_trials_test.cpp
                                  test/mlist_test.cpp)
target_link_libraries(quell_learner_test PRIVATE quell_learner quell_test_support quell_warnings)
gtest_discover_tests(quell_learner_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
