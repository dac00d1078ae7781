# The rooms' wall check on a project of its own: a core library that links middleware, through
# another library and inside generator expressions, fails the configuration by name; with
# QUELL_ROOMS_CLEAN it links none and configures.
cmake_minimum_required(VERSION 3.25)
project(rooms_check NONE)
include(${QUELL_SOURCE_DIR}/cmake/QuellRooms.cmake)
add_library(quell_dds INTERFACE)
add_library(helper INTERFACE)
if(NOT QUELL_ROOMS_CLEAN)
  target_link_libraries(helper INTERFACE $<$<CONFIG:Release>:$<BUILD_INTERFACE:quell_dds>>)
endif()
add_library(core INTERFACE)
target_link_libraries(core INTERFACE helper)
quell_assert_no_middleware(core)
