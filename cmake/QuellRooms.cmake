# The rooms' walls (docs/architecture.md "Rooms"): a core library links no middleware. Checked
# once every target exists, over everything the core links, directly or through others.
set(QUELL_MIDDLEWARE_TARGETS quell_dds quell_topics quell_idl_sources CycloneDDS::ddsc)

function(quell_assert_no_middleware target)
  # A deferred call's arguments are read when it runs: the name goes in as a literal.
  cmake_language(EVAL CODE
    "cmake_language(DEFER DIRECTORY \"${PROJECT_SOURCE_DIR}\" CALL _quell_check_no_middleware \"${target}\")")
endfunction()

function(_quell_check_no_middleware target)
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
      if(t IN_LIST QUELL_MIDDLEWARE_TARGETS OR t MATCHES "(^|/|lib)ddsc($|[.])")
        message(FATAL_ERROR "${target} is a core library and must not link middleware, but it links ${t} "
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
