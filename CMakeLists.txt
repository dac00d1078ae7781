cmake_minimum_required(VERSION 3.25)
project(quell VERSION 0.1.0 DESCRIPTION "Learning input shaping on a DDS-distributed robot simulation"
        LANGUAGES C CXX)  # C: idlc_generate makes C sources

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(QUELL_WERROR "Treat warnings as errors" OFF)
option(QUELL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(QUELL_FUZZ "Also build the libFuzzer targets of tests/fuzz (clang; the debug preset)" OFF)
# tests/run's presets: a test tool that is missing (Fast DDS, tshark) fails the configuration
# instead of leaving its tests out (deploy/launch installs only what running needs).
option(QUELL_ALL_TESTS "Fail the configuration when a test's tool is missing" OFF)

find_package(CycloneDDS 0.10 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(OpenSSL REQUIRED)   # SHA-256 of the determinism witnesses
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

# Bit-identical results across builds and placements: no fused multiply-add contraction.
add_compile_options(-ffp-contract=off)

if(QUELL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(QUELL_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "QUELL_FUZZ needs clang (libFuzzer): use the debug preset")
endif()

# Warnings for Quell's own code (not for the C that idlc generates).
add_library(quell_warnings INTERFACE)
target_compile_options(quell_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual $<$<BOOL:${QUELL_WERROR}>:-Werror>>)

# The install's layout as seen from bin (one definition: resources.cpp finds the launch's files
# and the nodes by it, cmake/QuellInstall.cmake puts them there): the launch's files and the
# report's Python in share/quell, the nodes off PATH in libexec/quell.
include(GNUInstallDirs)
file(RELATIVE_PATH QUELL_DATA_FROM_BIN "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_DATADIR}/quell")
file(RELATIVE_PATH QUELL_NODES_FROM_BIN "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_LIBEXECDIR}/quell")

enable_testing()
include(GoogleTest)
include(cmake/QuellRooms.cmake)

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(apps)
add_subdirectory(tests)
include(cmake/QuellInstall.cmake)
