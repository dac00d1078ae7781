# The topics: one IDL file per topic (Common.idl holds the shared types). idlc makes C types
# with their type information kept, so that external DDS tools can discover them.
idlc_generate(TARGET quell_idl_sources
  FILES Common.idl Trial.idl JointCommand.idl JointTorque.idl PlantState.idl Acceleration.idl Status.idl
        TrialResult.idl
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
  WARNINGS no-implicit-extensibility)

# idlc_generate's target is an INTERFACE library whose C sources would be compiled into every
# consumer; compile them once here instead.
add_library(quell_topics STATIC)
target_link_libraries(quell_topics PRIVATE quell_idl_sources PUBLIC CycloneDDS::ddsc)
target_include_directories(quell_topics PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
