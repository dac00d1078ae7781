add_subdirectory(common)
add_subdirectory(plant)
add_subdirectory(shaper)
add_subdirectory(servo)
