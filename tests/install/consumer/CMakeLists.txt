# A project outside Quell that finds an installed Quell (tests/install/check).
cmake_minimum_required(VERSION 3.25)
project(quell_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Quell 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE Quell::learner Quell::shaper)
