# The DDS layer: RAII entities, QoS profiles, waitset with shutdown guard, the validation of
# topic samples, the lockstep cycle handshake (tick level: TickInput/TickOutput; trial level:
# Session), and the nodes' common shape (node.hpp).

# The loopback configuration is compiled in, from the one file users see.
set(QUELL_LOOPBACK_XML ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${QUELL_LOOPBACK_XML})
file(READ ${QUELL_LOOPBACK_XML} QUELL_LOOPBACK_CONFIG)
configure_file(quell_loopback_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/quell_loopback_config.hpp @ONLY)

add_library(quell_dds
  src/error.cpp
  src/validate.cpp
  src/qos.cpp
  src/participant.cpp
  src/entities.cpp
  src/waitset.cpp
  src/tick_sequence.cpp
  src/peer_table.cpp
  src/session.cpp
  src/on_arrival.cpp
  src/node.cpp)
target_include_directories(quell_dds
  PUBLIC include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(quell_dds PUBLIC quell_base quell_command_line quell_topics CycloneDDS::ddsc CLI11::CLI11 PRIVATE quell_version quell_warnings)

add_executable(quell_dds_test
  test/qos_test.cpp
  test/errors_test.cpp
  test/entities_test.cpp
  test/tick_sequence_test.cpp
  test/validate_test.cpp
  test/peer_table_test.cpp
  test/cli_test.cpp)
target_compile_definitions(quell_dds_test PRIVATE QUELL_LOOPBACK_XML_PATH="${QUELL_LOOPBACK_XML}")
target_link_libraries(quell_dds_test PRIVATE quell_dds quell_test_support quell_warnings)
gtest_discover_tests(quell_dds_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
