# The base: what every room uses and no middleware: the strict TOML reader (config.hpp), SHA-256
# (digest.hpp), units, exit codes, name lists, the rule of a shaper's impulses (impulse_rule.hpp), and the command line's
# decimal numbers (cli.hpp, over CLI11).
add_library(quell_base src/config.cpp src/digest.cpp src/impulse_rule.cpp)
target_include_directories(quell_base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(quell_base PUBLIC CLI11::CLI11 PRIVATE OpenSSL::Crypto tomlplusplus::tomlplusplus quell_warnings)
quell_assert_no_middleware(quell_base)

add_executable(quell_base_test test/config_test.cpp test/digest_test.cpp)
target_link_libraries(quell_base_test PRIVATE quell_base quell_test_support quell_warnings)
gtest_discover_tests(quell_base_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

# The version and commit (version.hpp): a source written at every build by
# cmake/QuellVersion.cmake, rewritten only when they change; linked by the commands and by
# what writes summary.json, not by the cores.
set(QUELL_VERSION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(quell_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${QUELL_VERSION_SOURCE} -P ${PROJECT_SOURCE_DIR}/cmake/QuellVersion.cmake
  BYPRODUCTS ${QUELL_VERSION_SOURCE}
  COMMENT "" VERBATIM)
add_library(quell_version STATIC ${QUELL_VERSION_SOURCE})
add_dependencies(quell_version quell_version_source)
target_include_directories(quell_version PUBLIC include)
target_link_libraries(quell_version PRIVATE quell_warnings)

# Every command's command line (command_line.hpp): CLI11 with the version flag.
add_library(quell_command_line src/command_line.cpp)
target_link_libraries(quell_command_line PUBLIC quell_base CLI11::CLI11 PRIVATE quell_version quell_warnings)
quell_assert_no_middleware(quell_command_line)
