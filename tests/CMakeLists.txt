find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
# IPOPT is a test-only oracle: the optimal-control tests compare our solvers against it.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
include(GoogleTest)

# Shared test helpers (the allocation and I/O counters interpose malloc and the C library's I/O
# functions only in programs that use them).
add_library(mavmpc_test_support STATIC support/allocation_counter.cpp support/io_counter.cpp)
target_include_directories(mavmpc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(mavmpc_test_support PRIVATE ${MAVMPC_WARNINGS})

# One test program per part: tests/<part>/*.cpp -> mavmpc_test_<part>.
file(GLOB MAVMPC_TEST_PARTS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(part IN LISTS MAVMPC_TEST_PARTS)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${part} OR part STREQUAL "consumer"
     OR part STREQUAL "data"
     OR part STREQUAL "support" OR part STREQUAL "cli")
    continue()
  endif()
  file(GLOB part_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*.cpp)
  if(NOT part_sources)
    continue()
  endif()
  add_executable(mavmpc_test_${part} ${part_sources})
  target_link_libraries(mavmpc_test_${part} PRIVATE mavmpc::mavmpc GTest::gtest GTest::gtest_main
                                                    GTest::gmock yaml-cpp PkgConfig::IPOPT
                                                    mavmpc_test_support)
  target_include_directories(mavmpc_test_${part} PRIVATE ${PROJECT_SOURCE_DIR}/src
                                                         ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(mavmpc_test_${part} PRIVATE ${MAVMPC_WARNINGS})
  target_compile_definitions(mavmpc_test_${part} PRIVATE
    MAVMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MAVMPC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(mavmpc_test_${part} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${part})
endforeach()

# The fuzzers' corpus replayed through their own entry (fuzz/fuzz_entry.cpp), in every build.
target_link_libraries(mavmpc_test_fuzz_regression PRIVATE mavmpc_fuzz_entry)

# Install the library into a scratch prefix and build a separate consumer project against it.
add_test(NAME consumer.find_package
         COMMAND ${CMAKE_COMMAND}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(consumer.find_package PROPERTIES LABELS consumer TIMEOUT 600)

# The command line end to end (needs the mavmpc program).
if(TARGET mavmpc_cli)
  add_test(NAME cli.end_to_end
           COMMAND ${CMAKE_COMMAND} -DMAVMPC=$<TARGET_FILE:mavmpc_cli>
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${PROJECT_BINARY_DIR}/cli_test
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.cmake)
  set_tests_properties(cli.end_to_end PROPERTIES LABELS cli TIMEOUT 600)
  # Locks, atomic outputs, signals, strict values, error texts, exit codes (~20 s).
  add_test(NAME cli.robustness
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/robustness_test.sh $<TARGET_FILE:mavmpc_cli>
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/cli_robustness_test)
  set_tests_properties(cli.robustness PROPERTIES LABELS cli TIMEOUT 300)
endif()

# MAVLink against an independent implementation: node-mavlink (tests/mavlink/node/, installed by
# `npm ci` from its package-lock.json; scripts/test.sh does that) decodes frames our encoder wrote
# and encodes frames our decoder must read (through the mavlink_crosscheck tool), and plays a
# vehicle over loopback UDP against `mavmpc fly`.
add_executable(mavlink_crosscheck mavlink/tool/crosscheck_tool.cpp)
target_link_libraries(mavlink_crosscheck PRIVATE mavmpc::mavmpc nlohmann_json::nlohmann_json)
target_compile_options(mavlink_crosscheck PRIVATE ${MAVMPC_WARNINGS})
find_program(MAVMPC_NODE node)
if(TARGET mavmpc_cli)
  if(NOT MAVMPC_NODE)
    message(FATAL_ERROR "node not found: the MAVLink cross-check needs Node.js "
                        "(scripts/install_deps.sh installs Debian's nodejs and npm)")
  endif()
  add_test(NAME mavlink.node_mavlink_crosscheck
           COMMAND ${MAVMPC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mavlink/node/crosscheck.mjs
                   --tool $<TARGET_FILE:mavlink_crosscheck> --mavmpc $<TARGET_FILE:mavmpc_cli>
                   --source ${PROJECT_SOURCE_DIR} --work ${PROJECT_BINARY_DIR}/mavlink_node)
  set_tests_properties(mavlink.node_mavlink_crosscheck PROPERTIES LABELS mavlink TIMEOUT 120)

  # `mavmpc sim` and `mavmpc fly` as two processes on loopback UDP (real time, bounded).
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  # Under a sanitizer the controller runs several times slower (the NMPC's tick 3-4 ms under
  # ASan at -O1), a delay the tracking bound is not about: the script is told.
  set(MAVMPC_E2E_BUILD_FLAGS "")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    set(MAVMPC_E2E_BUILD_FLAGS "--sanitized")
  endif()
  foreach(flight IN ITEMS step_x:lmpc step_x:nmpc aggressive_wind:lmpc aggressive_wind:nmpc
                          link_loss:lmpc fallback_messages:pid sigint:nmpc reference_origin:pid
                          sigint_on_ground:pid)
    string(REPLACE ":" "." name ${flight})
    add_test(NAME mavlink.e2e.${name}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mavlink/e2e_flight.py
                     --mavmpc $<TARGET_FILE:mavmpc_cli> --source ${PROJECT_SOURCE_DIR}
                     --work ${PROJECT_BINARY_DIR}/mavlink_e2e --case ${flight}
                     ${MAVMPC_E2E_BUILD_FLAGS})
    # Real time: alone, so a busy core does not add latency to the flight being judged.
    set_tests_properties(mavlink.e2e.${name} PROPERTIES LABELS mavlink TIMEOUT 180 RUN_SERIAL TRUE)
  endforeach()

  # ArduPilot's ArduCopter SITL (../shared/sitl/arducopter beside the checkout) flown by every
  # controller and by its own position controller, in parallel on separate instances (about 4
  # minutes, real time). Skipped (exit 77) with a message where the binary is absent;
  # scripts/test.sh fails when the binary is there and this did not run and pass.
  add_test(NAME sitl.arducopter
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sitl/arducopter_suite.py
                   --mavmpc $<TARGET_FILE:mavmpc_cli> --source ${PROJECT_SOURCE_DIR}
                   --work ${PROJECT_BINARY_DIR}/sitl)
  set_tests_properties(sitl.arducopter PROPERTIES LABELS sitl TIMEOUT 600 RUN_SERIAL TRUE
                                                  SKIP_RETURN_CODE 77)

  # `mavmpc sysid` on a DataFlash log of ArduCopter SITL flying the excitation (real time, about
  # 90 s; skipped, exit 77, without ../shared/sitl/arducopter).
  add_test(NAME sitl.sysid_arducopter
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sitl/sysid_arducopter.py
                   --mavmpc $<TARGET_FILE:mavmpc_cli> --source ${PROJECT_SOURCE_DIR}
                   --work ${PROJECT_BINARY_DIR}/sitl_sysid)
  set_tests_properties(sitl.sysid_arducopter PROPERTIES LABELS sitl TIMEOUT 300 RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77)
endif()
