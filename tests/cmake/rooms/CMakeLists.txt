# The rooms' wall check on a project of its own: a core library that links middleware, through
# another library and inside generator expressions, fails the configuration by name; with
# QUELL_ROOMS_CLEAN it links none and configures. With QUELL_ROOMS_CAMPAIGN (db, io, clean) the
# campaign core's wall is checked instead.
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
if(QUELL_ROOMS_CAMPAIGN)
  # The campaign core's wall: no database or JSON either (through the helper), no file I/O in its
  # sources (QUELL_ROOMS_CAMPAIGN=io: a source of it includes <fstream>).
  add_library(SQLite::SQLite3 INTERFACE IMPORTED)
  if(QUELL_ROOMS_CAMPAIGN STREQUAL "db")
    target_link_libraries(helper INTERFACE $<LINK_ONLY:SQLite::SQLite3>)
  endif()
  set(room ${CMAKE_CURRENT_BINARY_DIR}/campaign_room)
  file(MAKE_DIRECTORY ${room}/src)
  if(QUELL_ROOMS_CAMPAIGN STREQUAL "io")
    file(WRITE ${room}/src/core.cpp "#include <fstream>\n")
  else()
    file(WRITE ${room}/src/core.cpp "#include <vector>\n")
  endif()
  set_target_properties(core PROPERTIES QUELL_ROOM_DIR ${room})
  quell_assert_campaign_core(core)
else()
  quell_assert_no_middleware(core)
endif()
