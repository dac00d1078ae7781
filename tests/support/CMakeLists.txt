# Helpers shared by Quell's tests: child processes with timeouts, launches run to their end,
# DDS isolation, and a test main that runs every test in a private network namespace.
find_package(nlohmann_json 3 REQUIRED)
add_library(quell_test_support STATIC process.cpp launch.cpp test_main.cpp)
target_include_directories(quell_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quell_test_support PUBLIC GTest::gtest nlohmann_json::nlohmann_json PRIVATE quell_warnings)
