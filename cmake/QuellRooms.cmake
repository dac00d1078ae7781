# The rooms' walls (docs/architecture.md "Rooms"): a core library links no middleware, and the
# campaign core no database or JSON either, nor includes a header of file I/O. Checked once every
# target exists, over everything the core links, directly or through others.
set(QUELL_MIDDLEWARE_TARGETS quell_dds quell_topics quell_idl_sources CycloneDDS::ddsc)
set(QUELL_STORAGE_TARGETS SQLite::SQLite3 nlohmann_json::nlohmann_json quell_app)
set(QUELL_FILE_HEADERS fstream filesystem cstdio sqlite3.h nlohmann/json.hpp dds/dds.h)

function(quell_assert_no_middleware target)
  # A deferred call's arguments are read when it runs: the name goes in as a literal.
  cmake_language(EVAL CODE
    "cmake_language(DEFER DIRECTORY \"${PROJECT_SOURCE_DIR}\" CALL _quell_check_no_middleware \"${target}\")")
endfunction()

function(quell_assert_campaign_core target)
  cmake_language(EVAL CODE
    "cmake_language(DEFER DIRECTORY \"${PROJECT_SOURCE_DIR}\" CALL _quell_check_no_middleware \"${target}\" STORAGE)")
  _quell_check_no_file_io(${target})
endfunction()

# The target's own sources and the headers beside them include no header of file I/O, storage or DDS.
function(_quell_check_no_file_io target)
  get_target_property(dir ${target} QUELL_ROOM_DIR)  # a test's room; else the target's own folder
  if(NOT dir)
    get_target_property(dir ${target} SOURCE_DIR)
  endif()
  file(GLOB_RECURSE files ${dir}/src/*.cpp ${dir}/src/*.hpp ${dir}/include/*.hpp)
  foreach(f IN LISTS files)
    file(STRINGS ${f} includes REGEX "^#include")
    foreach(line IN LISTS includes)
      foreach(h IN LISTS QUELL_FILE_HEADERS)
        if(line MATCHES "[<\"]${h}[>\"]")
          message(FATAL_ERROR "${target} is the campaign core and must do no file I/O, but ${f} includes ${h} "
                              "(docs/architecture.md \"Rooms\")")
        endif()
      endforeach()
    endforeach()
  endforeach()
endfunction()

function(_quell_check_no_middleware target)
  set(forbidden ${QUELL_MIDDLEWARE_TARGETS})
  set(what "middleware")
  if(ARGV1 STREQUAL "STORAGE")
    list(APPEND forbidden ${QUELL_STORAGE_TARGETS})
    set(what "middleware, a database or JSON")
  endif()
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue item)
    # A generator expression ($<LINK_ONLY:x>, $<$<CONFIG:Release>:x>, nested ones) is read as the
    # names in it: every one that is a target, or a middleware name, counts.
    string(REPLACE "::" "@@" item "${item}")  # a namespaced target keeps its ::, a genex's : splits
    string(REGEX MATCHALL "[A-Za-z0-9_.+@/-]+" names "${item}")
    foreach(t IN LISTS names)
      string(REPLACE "@@" "::" t "${t}")
      if(t STREQUAL "" OR t IN_LIST seen)
        continue()
      endif()
      list(APPEND seen ${t})
      if(t IN_LIST forbidden OR t MATCHES "(^|/|lib)ddsc($|[.])" OR (what MATCHES "JSON" AND t MATCHES "(^|/|lib)sqlite3($|[.])"))
        message(FATAL_ERROR "${target} is a core library and must not link ${what}, but it links ${t} "
                            "(docs/architecture.md \"Rooms\")")
      endif()
      if(TARGET ${t})
        get_target_property(alias ${t} ALIASED_TARGET)
        if(alias)
          list(APPEND queue ${alias})
        endif()
        get_target_property(type ${t} TYPE)
        foreach(property INTERFACE_LINK_LIBRARIES INTERFACE_LINK_LIBRARIES_DIRECT)
          get_target_property(libs ${t} ${property})
          if(libs)
            list(APPEND queue ${libs})
          endif()
        endforeach()
        if(NOT type STREQUAL "INTERFACE_LIBRARY")
          get_target_property(libs ${t} LINK_LIBRARIES)
          if(libs)
            list(APPEND queue ${libs})
          endif()
        endif()
      endif()
    endforeach()
  endwhile()
endfunction()
