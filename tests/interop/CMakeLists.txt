# Interoperability with DDS tools outside Quell (issue #6): Eclipse Fast DDS programs that
# watch a launch and play its accelerometer, a tshark capture of its RTPS traffic, and
# Cyclone's ddsperf sharing its domain.
# Their tools are tests/run's packages (tools/ensure-packages test), not deploy/launch's: without
# them these tests are left out, said at configure time, except under QUELL_ALL_TESTS.
find_package(fastrtps 2.9 QUIET)  # Debian libfastrtps-dev
find_package(fastcdr QUIET)
find_package(nlohmann_json 3 REQUIRED)
find_program(FASTDDSGEN fastddsgen)
find_program(TSHARK tshark)
find_program(DDSPERF ddsperf)
set(missing "")
foreach(pair IN ITEMS "fastrtps_FOUND:Fast DDS" "fastcdr_FOUND:Fast CDR" "FASTDDSGEN:fastddsgen" "TSHARK:tshark"
                     "DDSPERF:ddsperf")
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 found)
  list(GET pair 1 name)
  if(NOT ${found})
    list(APPEND missing "${name}")
  endif()
endforeach()
list(JOIN missing ", " missing)
if(missing)
  if(QUELL_ALL_TESTS)
    message(FATAL_ERROR "tests/interop needs ${missing}: tools/ensure-packages test installs them")
  endif()
  message(STATUS "tests/interop left out (${missing} missing: tools/ensure-packages test installs them)")
  return()
endif()

# Fast DDS type support from Quell's own IDL files, generated into the build tree at build
# time (never committed). Without -typeobject: Cyclone 0.10 rejects the TYPE_INFORMATION
# Fast DDS 2.9 would send, and matches by type name alone.
set(idl_names Common Trial PlantState Acceleration Status TrialResult)  # what the programs use
set(idl_copy_dir ${CMAKE_CURRENT_BINARY_DIR}/idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds_types)
set(idl_copies)
set(gen_sources)
foreach(name IN LISTS idl_names)
  add_custom_command(
    OUTPUT ${idl_copy_dir}/${name}.idl
    COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/idl/${name}.idl -DOUT=${idl_copy_dir}/${name}.idl
            -P ${CMAKE_CURRENT_SOURCE_DIR}/idl_for_fastddsgen.cmake
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/${name}.idl ${CMAKE_CURRENT_SOURCE_DIR}/idl_for_fastddsgen.cmake
    COMMENT "IDL ${name}.idl for fastddsgen"
    VERBATIM)
  list(APPEND idl_copies ${idl_copy_dir}/${name}.idl)
  list(APPEND gen_sources ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
endforeach()
set(gen_headers)
foreach(name IN LISTS idl_names)
  list(APPEND gen_headers ${gen_dir}/${name}.h ${gen_dir}/${name}PubSubTypes.h)
endforeach()
add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -replace -cs -d ${gen_dir} -I ${idl_copy_dir} ${idl_copies}
  DEPENDS ${idl_copies}
  COMMENT "fastddsgen: Fast DDS type support for ${idl_names}"
  VERBATIM)

# The generated code is eProsima's, not ours: no Quell warnings on it.
add_library(quell_fastdds_types STATIC ${gen_sources})
target_include_directories(quell_fastdds_types PUBLIC ${gen_dir})
target_link_libraries(quell_fastdds_types PUBLIC fastrtps fastcdr)

# The Fast DDS side of Quell's conventions: loopback participant, QoS profiles, identities.
add_library(quell_fastdds_peer STATIC fastdds_peer.cpp)
# Quell's DDS-free headers (quell/identity_tag.hpp): the tag is the same text on both sides.
target_include_directories(quell_fastdds_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/components/dds/include
                                                  ${PROJECT_SOURCE_DIR}/components/base/include)
target_link_libraries(quell_fastdds_peer PUBLIC quell_fastdds_types PRIVATE quell_warnings)

add_executable(quell_fastdds_listener fastdds_listener.cpp)
target_link_libraries(quell_fastdds_listener PRIVATE quell_fastdds_peer OpenSSL::Crypto CLI11::CLI11 quell_warnings)

add_executable(quell_fastdds_accel fastdds_accel.cpp)
target_link_libraries(quell_fastdds_accel PRIVATE quell_fastdds_peer CLI11::CLI11 quell_warnings)

add_executable(interop_test interop.cpp fastdds_test.cpp tshark_test.cpp ddsperf_test.cpp)
target_link_libraries(interop_test PRIVATE quell_dds quell_test_support nlohmann_json::nlohmann_json quell_warnings)
target_compile_definitions(interop_test PRIVATE
  QUELL_LAUNCH_BIN="$<TARGET_FILE:quell-launch>"
  QUELL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  QUELL_ACCEL_BIN="$<TARGET_FILE:quell-accel>"
  QUELL_FASTDDS_LISTENER_BIN="$<TARGET_FILE:quell_fastdds_listener>"
  QUELL_FASTDDS_ACCEL_BIN="$<TARGET_FILE:quell_fastdds_accel>"
  QUELL_TSHARK_BIN="${TSHARK}"
  QUELL_DDSPERF_BIN="${DDSPERF}")
add_dependencies(interop_test quell-launch quell_fastdds_listener quell_fastdds_accel)
gtest_discover_tests(interop_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 300)
