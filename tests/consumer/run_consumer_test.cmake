# Installs the built library into a scratch prefix, then configures, builds and runs
# tests/consumer against it. Fails if any step fails.
set(prefix ${BINARY_DIR}/consumer_test/prefix)
set(build ${BINARY_DIR}/consumer_test/build)
file(REMOVE_RECURSE ${BINARY_DIR}/consumer_test)
function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix} --component Unspecified)
# A consumer needs neither nlohmann-json nor anything else the library uses only inside.
file(GLOB exported ${prefix}/lib*/cmake/mavmpc/*.cmake)
foreach(f IN LISTS exported)
  file(READ ${f} text)
  string(FIND "${text}" "nlohmann" pos)
  if(NOT pos EQUAL -1)
    message(FATAL_ERROR "${f} requires nlohmann-json of a consumer")
  endif()
endforeach()
if(NOT exported)
  message(FATAL_ERROR "no package config installed under ${prefix}/lib*/cmake/mavmpc")
endif()
# The plot scripts `mavmpc compare` and `mavmpc sysid` look for in the data directory
# (apps/mavmpc/cmd_compare.cpp, cmd_sysid.cpp): without them an installed CLI skips plots.
foreach(script plot_compare.py plot_sweeps.py plot_latency.py plot_setup.py plot_sysid.py)
  if(NOT EXISTS ${prefix}/share/mavmpc/scripts/${script})
    message(FATAL_ERROR "${script} is not installed under ${prefix}/share/mavmpc/scripts")
  endif()
endforeach()
# Same compiler and flags as the library (a sanitizer build's library needs the sanitizer runtime).
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${build} -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
run(${CMAKE_COMMAND} --build ${build})
run(${build}/consumer ${prefix}/share/mavmpc/config/vehicles/neo.yaml)
message(STATUS "consumer project built and ran against the installed mavmpc")
