# The base: what every room uses and no middleware: the strict TOML reader (config.hpp), SHA-256
# (digest.hpp), units, and the command line's decimal numbers (cli.hpp, over CLI11).
add_library(quell_base src/config.cpp src/digest.cpp)
target_include_directories(quell_base PUBLIC include)
target_link_libraries(quell_base PUBLIC CLI11::CLI11 PRIVATE OpenSSL::Crypto tomlplusplus::tomlplusplus quell_warnings)
quell_assert_no_middleware(quell_base)

add_executable(quell_base_test test/config_test.cpp test/digest_test.cpp)
target_link_libraries(quell_base_test PRIVATE quell_base quell_test_support quell_warnings)
gtest_discover_tests(quell_base_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
