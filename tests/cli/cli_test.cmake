# End-to-end checks of the mavmpc command line: run, compare --quick, compare --faults, bench,
# sysid and the
# errors for bad input. Invoked by CTest with -DMAVMPC=<binary> -DSOURCE_DIR -DWORK_DIR.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(expect_run rc_expected)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL rc_expected)
    message(FATAL_ERROR "expected exit ${rc_expected}, got ${rc}: ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_contains text)
  string(FIND "${last_output}" "${text}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "output lacks '${text}':\n${last_output}")
  endif()
endfunction()

function(expect_file path)
  if(NOT EXISTS ${path})
    message(FATAL_ERROR "missing file ${path}")
  endif()
endfunction()

# run: writes log.csv and results.json and prints the summary table.
expect_run(0 ${MAVMPC} run --scenario config/scenarios/step_x.yaml --controller lmpc
           --out ${WORK_DIR}/run)
expect_contains("step: rise")
expect_file(${WORK_DIR}/run/log.csv)
expect_file(${WORK_DIR}/run/results.json)

# Bad input: a typo'd scenario key and an unknown controller exit with 2 and name the problem.
file(READ ${SOURCE_DIR}/config/scenarios/hover_no_wind.yaml hover)
string(REPLACE "duration_s:" "duraton_s:" typo "${hover}")
string(REPLACE "../vehicles/" "${SOURCE_DIR}/config/vehicles/" typo "${typo}")
file(WRITE ${WORK_DIR}/typo.yaml "${typo}")
expect_run(2 ${MAVMPC} run --scenario ${WORK_DIR}/typo.yaml --controller pid --out ${WORK_DIR}/x)
expect_contains("unknown key 'duraton_s'")
expect_run(2 ${MAVMPC} run --scenario config/scenarios/step_x.yaml --controller mpc
           --out ${WORK_DIR}/x)
expect_contains("unknown controller 'mpc'")

# compare --faults: the campaign over config/faults for every controller; every run as expected
# or a documented known issue (exit 0), faults.md and faults.json written.
expect_run(0 ${MAVMPC} compare --faults --out ${WORK_DIR}/faults)
expect_contains("table: ")
expect_file(${WORK_DIR}/faults/faults.md)
expect_file(${WORK_DIR}/faults/faults.json)
expect_file(${WORK_DIR}/faults/runs/rotor_loss_hexa/nmpc/log.csv)
file(READ ${WORK_DIR}/faults/faults.md faults_md)
string(FIND "${faults_md}" "| rotor_loss_hexa | nmpc |" has_row)
if(has_row EQUAL -1)
  message(FATAL_ERROR "faults.md lacks the rotor-loss row:\n${faults_md}")
endif()
# The table's findings (config/reports/faults.md renders them) are in faults.json too.
file(READ ${WORK_DIR}/faults/faults.json faults_json)
string(JSON fault_findings ERROR_VARIABLE no_findings GET "${faults_json}" findings faults scenarios)
if(no_findings)
  message(FATAL_ERROR "faults.json lacks findings.faults.scenarios: ${no_findings}")
endif()

# compare --quick: report, results, logs and plots (or a note that plots were skipped).
expect_run(0 ${MAVMPC} compare --quick --out ${WORK_DIR}/compare)
expect_file(${WORK_DIR}/compare/report.md)
expect_file(${WORK_DIR}/compare/results.json)
expect_file(${WORK_DIR}/compare/runs/step_x/lmpc/seed1/log.csv)
file(READ ${WORK_DIR}/compare/report.md report)
string(FIND "${report}" "## 4. Computation" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "report.md lacks the computation table")
endif()
# The latency experiment (circle_latency.yaml at 0/20/40 ms, predictor on/off) is in the report.
expect_file(${WORK_DIR}/compare/latency.json)
string(FIND "${report}" "## Odometry latency and the state predictor" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "report.md lacks the latency experiment")
endif()
string(FIND "${report}" "plots/step_x.png" has_plot)
string(FIND "${report}" "Plots were skipped" skipped)
if(has_plot EQUAL -1 AND skipped EQUAL -1)
  message(FATAL_ERROR "report.md neither links the plots nor says they were skipped")
endif()
if(NOT has_plot EQUAL -1)
  expect_file(${WORK_DIR}/compare/plots/step_x.png)
endif()

# compare --quick also runs the reduced sweeps: their sections are in the report and the sweep
# results in results.json.
foreach(section "## Aggressiveness sweep" "## Step sweep" "## Ablation" "## Command smoothness"
        "## What the sweeps show against the paper")
  string(FIND "${report}" "${section}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "report.md lacks '${section}'")
  endif()
endforeach()
file(READ ${WORK_DIR}/compare/results.json results)
# The findings report.md is rendered from (config/reports/comparison.md, latency.md).
foreach(key comparison latency)
  string(JSON found ERROR_VARIABLE no_findings TYPE "${results}" findings ${key})
  if(no_findings OR NOT found STREQUAL "OBJECT")
    message(FATAL_ERROR "results.json lacks findings.${key}: ${no_findings}")
  endif()
endforeach()
string(FIND "${results}" "\"aggressiveness\"" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "results.json lacks the sweeps")
endif()

# compare --sweep-only: only the aggressiveness sweep; by default log.csv of seed 1 only (every
# seed's results.json), with --keep-logs all every seed's log.
expect_run(0 ${MAVMPC} compare --sweep-only --seeds 2 --controllers nmpc --no-plots
           --out ${WORK_DIR}/sweep)
expect_file(${WORK_DIR}/sweep/runs/sweep_aggressive_a4.55/nmpc/seed1/log.csv)
expect_file(${WORK_DIR}/sweep/runs/sweep_aggressive_a4.55/nmpc/seed2/results.json)
if(EXISTS ${WORK_DIR}/sweep/runs/sweep_aggressive_a4.55/nmpc/seed2/log.csv)
  message(FATAL_ERROR "--keep-logs one (the default) kept the log of seed 2")
endif()
if(EXISTS ${WORK_DIR}/sweep/runs/step_x)
  message(FATAL_ERROR "--sweep-only ran the paper's experiments")
endif()
file(READ ${WORK_DIR}/sweep/report.md sweep_report)
string(FIND "${sweep_report}" "## Aggressiveness sweep" pos)
string(FIND "${sweep_report}" "## Step sweep" step_pos)
if(pos EQUAL -1 OR NOT step_pos EQUAL -1)
  message(FATAL_ERROR "--sweep-only report is not the aggressiveness sweep alone:\n${sweep_report}")
endif()
expect_run(0 ${MAVMPC} compare --sweep-only --seeds 2 --controllers nmpc --no-plots
           --keep-logs all --out ${WORK_DIR}/sweep_all)
expect_file(${WORK_DIR}/sweep_all/runs/sweep_aggressive_a4.55/nmpc/seed2/log.csv)

# bench prints the static and closed-loop cases of the bare controller.
expect_run(0 ${MAVMPC} bench --controller lmpc --repetitions 200)
expect_contains("10 m away in x, cold")
expect_contains("lmpc (bare)")
expect_contains("closed loop: step_x")
# --horizon keeps the horizon length (2 s) on a finer grid; --qp-method picks the QP path.
expect_run(0 ${MAVMPC} bench --controller nmpc --horizon 40 --qp-method riccati --repetitions 20)
expect_contains("N = 40, dt = 0.0500 s, QP riccati")
# A bad value exits 2, as every bad input.
expect_run(2 ${MAVMPC} bench --controller lmpc --qp-method dense --repetitions 20)
expect_contains("--qp-method: dense not in {auto,condensed,riccati}")
# --docs: a page's bench block rewritten from the run, its data beside the page; a page without
# the block, a missing page and --docs or --realism with --faults are refused before anything runs.
file(WRITE ${WORK_DIR}/page.md "head\n<!-- bench:pid -->\nold\n<!-- /bench -->\ntail\n")
expect_run(0 ${MAVMPC} bench --controller pid --repetitions 20 --docs ${WORK_DIR}/page.md)
file(READ ${WORK_DIR}/page.md page)
if(NOT page MATCHES "Generated by `mavmpc bench --controller pid --repetitions 20 --docs ")
  message(FATAL_ERROR "bench --docs did not rewrite the block:\n${page}")
endif()
if(NOT page MATCHES "\\| closed loop: step_x \\|" OR NOT page MATCHES "tail\n$")
  message(FATAL_ERROR "bench --docs block lacks the closed loop or lost the page's tail:\n${page}")
endif()
expect_file(${WORK_DIR}/page_bench_pid.json)
expect_run(2 ${MAVMPC} bench --controller lmpc --repetitions 20 --docs ${WORK_DIR}/page.md)
expect_contains("page.md: needs one '<!-- bench:lmpc -->' line")
expect_run(2 ${MAVMPC} compare --quick --out ${WORK_DIR}/cmp_docs --docs ${WORK_DIR}/none.md)
expect_contains("none.md: cannot open page")
expect_run(2 ${MAVMPC} compare --quick --out ${WORK_DIR}/cmp_docs --docs ${WORK_DIR}/page.md)
expect_contains("page.md: holds no block this run makes")
expect_run(2 ${MAVMPC} compare --faults --out ${WORK_DIR}/cmp_docs --docs ${WORK_DIR}/page.md)
expect_contains("--docs: not with --faults")
expect_run(2 ${MAVMPC} compare --faults --out ${WORK_DIR}/cmp_docs --realism)
expect_contains("--realism: not with --faults")
# sysid on the simulator writes a vehicle-file snippet; a missing log is a clear error.
expect_run(0 ${MAVMPC} sysid --simulate config/vehicles/neo.yaml --signal steps --out ${WORK_DIR}/sysid)
expect_file(${WORK_DIR}/sysid/attitude_model.yaml)
expect_file(${WORK_DIR}/sysid/sysid.json)
file(READ ${WORK_DIR}/sysid/attitude_model.yaml snippet)
string(FIND "${snippet}" "roll_time_constant_s" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "attitude_model.yaml lacks roll_time_constant_s:\n${snippet}")
endif()
expect_run(2 ${MAVMPC} sysid --log ${WORK_DIR}/no_such_log.csv)
expect_contains("no_such_log.csv")
# An autopilot's own log, told by content: the segment, the signals, the mavlink: section.
expect_run(0 ${MAVMPC} sysid --log fuzz/seeds/dataflash_log/guided_nogps_doublet.BIN
           --out ${WORK_DIR}/sysid_bin)
expect_contains("command ATT.DesRoll, ATT.DesPitch, response ATT.Roll, ATT.Pitch")
expect_contains("mode 20 (GUIDED_NOGPS)")
expect_file(${WORK_DIR}/sysid_bin/mavlink.yaml)
file(READ ${WORK_DIR}/sysid_bin/mavlink.yaml snippet)
string(FIND "${snippet}" "hover_throttle: 0.39 " pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "mavlink.yaml lacks the hover throttle:\n${snippet}")
endif()
expect_run(0 ${MAVMPC} sysid --log fuzz/seeds/ulog_log/attitude_doublet.ulg --from 0.1 --to 0.5)
expect_contains("PX4 ULog log: command vehicle_attitude_setpoint.q_d")
expect_contains("(--from/--to)")
expect_run(2 ${MAVMPC} sysid --log fuzz/seeds/ulog_log/attitude_doublet.ulg --roll-col r)
expect_contains("column names (--time-col, --roll-col, ...) apply to CSV logs only")
expect_run(2 ${MAVMPC} sysid --log fuzz/seeds/ulog_log/attitude_doublet.ulg --from 2 --to 1)
expect_contains("'--to' = 1: must be after '--from' = 2")
message(STATUS "mavmpc command line checks passed")
