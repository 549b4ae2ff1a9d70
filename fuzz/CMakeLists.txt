# The entry shared by the fuzzers and tests/fuzz_regression (always built with the tests).
add_library(mavmpc_fuzz_entry STATIC fuzz_entry.cpp)
target_include_directories(mavmpc_fuzz_entry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavmpc_fuzz_entry PUBLIC mavmpc::mavmpc)
target_compile_options(mavmpc_fuzz_entry PRIVATE ${MAVMPC_WARNINGS})
# Scenario inputs resolve relative files (e.g. vehicle: ../vehicles/neo.yaml) against the shipped
# scenarios, so the seeds load completely.
target_compile_definitions(mavmpc_fuzz_entry
  PRIVATE MAVMPC_FUZZ_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios")

if(NOT MAVMPC_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MAVMPC_FUZZ needs clang (libFuzzer); use the 'fuzz' preset")
endif()
# The library and the entry are built with -fsanitize=fuzzer-no-link,address,undefined (the fuzz
# preset's CMAKE_CXX_FLAGS); the targets link libFuzzer's main.
foreach(target IN ITEMS vehicle_yaml scenario_yaml trajectory_csv sysid_log mavlink_stream
                       dataflash_log ulog_log)
  add_executable(fuzz_${target} fuzz_main.cpp)
  target_link_libraries(fuzz_${target} PRIVATE mavmpc_fuzz_entry)
  target_compile_definitions(fuzz_${target} PRIVATE MAVMPC_FUZZ_TARGET="${target}")
  target_compile_options(fuzz_${target} PRIVATE ${MAVMPC_WARNINGS})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
