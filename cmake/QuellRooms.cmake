# The rooms' walls (docs/architecture.md "Rooms"): a core library links no middleware. Checked
# once every target exists, over everything the core links, directly or through others.
set(QUELL_MIDDLEWARE_TARGETS quell_dds quell_topics CycloneDDS::ddsc)

function(quell_assert_no_middleware target)
  # A deferred call's arguments are read when it runs: the name goes in as a literal.
  cmake_language(EVAL CODE
    "cmake_language(DEFER DIRECTORY \"${PROJECT_SOURCE_DIR}\" CALL _quell_check_no_middleware \"${target}\")")
endfunction()

function(_quell_check_no_middleware target)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue t)
    # $<LINK_ONLY:x> and other generator expressions around a target name
    string(REGEX REPLACE "^\\$<[A-Z_]+:(.*)>$" "\\1" t "${t}")
    if(t IN_LIST seen OR t STREQUAL "")
      continue()
    endif()
    list(APPEND seen ${t})
    if(t IN_LIST QUELL_MIDDLEWARE_TARGETS)
      message(FATAL_ERROR "${target} is a core library and must not link middleware, but it links ${t} "
                          "(docs/architecture.md \"Rooms\")")
    endif()
    if(TARGET ${t})
      get_target_property(alias ${t} ALIASED_TARGET)
      if(alias)
        list(APPEND queue ${alias})
      endif()
      get_target_property(type ${t} TYPE)
      get_target_property(interface ${t} INTERFACE_LINK_LIBRARIES)
      if(interface)
        list(APPEND queue ${interface})
      endif()
      if(NOT type STREQUAL "INTERFACE_LIBRARY")
        get_target_property(direct ${t} LINK_LIBRARIES)
        if(direct)
          list(APPEND queue ${direct})
        endif()
      endif()
    endif()
  endwhile()
endfunction()
