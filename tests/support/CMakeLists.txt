# Helpers shared by Quell's tests: child processes with timeouts, DDS isolation, and a test
# main that runs every test in a private network namespace.
add_library(quell_test_support STATIC process.cpp test_main.cpp)
target_include_directories(quell_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quell_test_support PUBLIC GTest::gtest PRIVATE quell_warnings)
