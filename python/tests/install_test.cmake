# `cmake --install` of the python component into a scratch prefix, then `import mavmpc` from there
# (not from the build tree) and one short run of a scenario installed with it as package data.
# Fails if any step fails.
set(prefix ${BINARY_DIR}/python_install_test)
file(REMOVE_RECURSE ${prefix})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix}
                        --component python
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc}):\n${out}\n${err}")
endif()
set(code "import mavmpc, os, sys; p = os.path.realpath(mavmpc.__file__); \
assert p.startswith(os.path.realpath('${prefix}')), p; \
d = mavmpc.data_path('scenarios/step_x.yaml'); \
assert os.path.realpath(d).startswith(os.path.realpath('${prefix}')), d; \
s = mavmpc.load_scenario(d); s.duration_s = 3.0; \
r, log = mavmpc.run(s, 'lmpc'); assert not r['crashed'] and len(log['time_s']) == 300; print(p)")
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${INSTALL_DIR}
                        ${PYTHON} -c "${code}"
                WORKING_DIRECTORY ${prefix}  # not the build tree: '' on sys.path is the cwd
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import from the install failed (${rc}):\n${out}\n${err}")
endif()
message(STATUS "imported the installed module: ${out}")
