add_subdirectory(support)
if(QUELL_FUZZ)
  add_subdirectory(fuzz)  # the fuzz preset builds and runs only these
  return()
endif()
add_subdirectory(integration)
add_subdirectory(interop)
add_subdirectory(bench)
