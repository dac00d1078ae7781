add_subdirectory(support)
add_subdirectory(integration)
add_subdirectory(interop)
if(QUELL_FUZZ)
  add_subdirectory(fuzz)  # the debug preset (clang, sanitizers)
endif()
if(NOT QUELL_SANITIZE)
  add_subdirectory(bench)  # figures of optimised code: nothing to learn from them under ASan
endif()
