add_subdirectory(support)
add_subdirectory(integration)
add_subdirectory(interop)
add_subdirectory(bench)
