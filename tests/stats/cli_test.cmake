# End-to-end checks of `preylab stats` (ctest label "cli"). Values: tests/reference-values.md.
# Run: cmake -DPREYLAB=<preylab> -DDATA_DIR=<tests/stats/data> -P cli_test.cmake
function(run_preylab out_var expected_rc)
  execute_process(COMMAND ${PREYLAB} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "preylab ${ARGN}: exit ${rc}, expected ${expected_rc}\n${out}\n${err}")
  endif()
  set(${out_var} "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_match text regex)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "expected /${regex}/ in:\n${text}")
  endif()
endfunction()

# expect_json_near(json expected "low;high" key...): the JSON number at key... lies in
# [low, high] (CMake's if(LESS/GREATER) compare as doubles).
function(expect_json_near json expected bounds)
  string(JSON type TYPE "${json}" ${ARGN})
  if(NOT type STREQUAL "NUMBER")
    message(FATAL_ERROR "${ARGN} is ${type}, expected the number ${expected}")
  endif()
  string(JSON actual GET "${json}" ${ARGN})
  list(GET bounds 0 low)
  list(GET bounds 1 high)
  if(actual LESS low OR actual GREATER high)
    message(FATAL_ERROR "${ARGN} = ${actual}, expected ${expected} within [${low}, ${high}]")
  endif()
endfunction()

# B1 RoundingTimes: R friedman.test 11.142857142857142, df 2, p 0.003805040775511363.
run_preylab(text 0 stats friedman ${DATA_DIR}/rounding_times.csv)
expect_match("${text}" "Friedman chi-squared = 11\\.143, df = 2, p-value = 0\\.003805")
run_preylab(json 0 stats friedman ${DATA_DIR}/rounding_times.csv --json)
expect_json_near("${json}" 11.142857142857142 "11.14285714285713;11.14285714285715" statistic)
expect_json_near("${json}" 0.003805040775511363 "0.00380504077551135;0.00380504077551137" p_value)
string(JSON method GET "${json}" method)
string(JSON ties GET "${json}" ties_corrected)
string(JSON blocks GET "${json}" n_blocks)
if(NOT method STREQUAL "chi-square" OR NOT ties STREQUAL "ON" OR NOT blocks EQUAL 22)
  message(FATAL_ERROR "friedman json: method ${method}, ties ${ties}, blocks ${blocks}")
endif()
# B1 exact conditional p 0.0031498272816088088.
run_preylab(json 0 stats friedman ${DATA_DIR}/rounding_times.csv --exact --json)
expect_json_near("${json}" 0.0031498272816088088 "0.00314982728160880;0.00314982728160882" p_value)

# B6: incomplete block dropped; all tied -> NaN reported, exit 0.
run_preylab(json 0 stats friedman ${DATA_DIR}/incomplete.csv --json)
string(JSON dropped GET "${json}" n_dropped)
if(NOT dropped EQUAL 1)
  message(FATAL_ERROR "expected 1 dropped block, got ${dropped}")
endif()
expect_json_near("${json}" 0.2635971 "0.26359705;0.26359715" p_value)
run_preylab(json 0 stats friedman ${DATA_DIR}/tied.csv --json)
string(JSON statistic TYPE "${json}" statistic)
string(JSON status GET "${json}" status)
if(NOT statistic STREQUAL "NULL" OR NOT status STREQUAL "undefined")
  message(FATAL_ERROR "all-tied: statistic ${statistic}, status ${status}")
endif()

# C1: exact one-tailed 7/512 = 0.013671875, two-sided 14/512.
run_preylab(text 0 stats permutation ${DATA_DIR}/depression.csv --a x --b y)
expect_match("${text}" "p-value = 0\\.01367")
expect_match("${text}" "greater than 0")
run_preylab(json 0 stats permutation ${DATA_DIR}/depression.csv --a x --b y
            --alternative two-sided --json)
expect_json_near("${json}" 0.02734375 "0.02734375;0.02734375" p_value)
string(JSON method GET "${json}" method)
if(NOT method STREQUAL "exact")
  message(FATAL_ERROR "expected exact, got ${method}")
endif()
# Seeded Monte Carlo: reproducible, and within 4 SE of 7/512 (SE = 3.7e-4 at B = 1e5).
run_preylab(json1 0 stats permutation ${DATA_DIR}/depression.csv --a x --b y
            --resamples 100000 --seed 9 --json)
run_preylab(json2 0 stats permutation ${DATA_DIR}/depression.csv --a x --b y
            --resamples 100000 --seed 9 --json)
string(JSON p1 GET "${json1}" p_value)
string(JSON p2 GET "${json2}" p_value)
if(NOT p1 STREQUAL p2)
  message(FATAL_ERROR "seeded Monte Carlo not reproducible: ${p1} vs ${p2}")
endif()
expect_json_near("${json1}" 0.013671875 "0.01219;0.01515" p_value)
run_preylab(text 1 stats permutation ${DATA_DIR}/depression.csv --a x --b y --exact
            --resamples 10)
run_preylab(text 2 stats permutation ${DATA_DIR}/depression.csv --a x --b nope)

# Post-hoc over the 3 RoundingTimes columns, Holm.
run_preylab(json 0 stats posthoc ${DATA_DIR}/rounding_times.csv --json)
string(JSON pairs LENGTH "${json}" comparisons)
string(JSON adjust GET "${json}" adjust)
if(NOT pairs EQUAL 3 OR NOT adjust STREQUAL "holm")
  message(FATAL_ERROR "posthoc: ${pairs} comparisons, adjust ${adjust}")
endif()
run_preylab(text 0 stats posthoc ${DATA_DIR}/rounding_times.csv)
expect_match("${text}" "P value adjustment method: holm")

# D1 Holm and Hochberg.
run_preylab(text 0 stats adjust 0.001 0.002 0.003 0.004 0.005 0.05 0.06 0.07 0.08 0.09)
expect_match("${text}" "^\\[1\\] 0\\.01 0\\.018 0\\.024 0\\.028 0\\.03 0\\.25 0\\.25 0\\.25 0\\.25 0\\.25")
run_preylab(json 0 stats adjust --method hochberg --json 0.001 0.002 0.003 0.004 0.005 0.05 0.06
            0.07 0.08 0.09)
expect_json_near("${json}" 0.09 "0.0899999999;0.0900000001" adjusted 5)
run_preylab(text 1 stats adjust --method holm-sidak 0.01 0.02)

# Floors (tests/reference-values.md C3, docs/method.md §7).
run_preylab(json 0 stats floor --pairs 5 --k 3 --json)
expect_json_near("${json}" 0.09375 "0.09375;0.09375" permutation_adjusted_floor_p)
string(JSON can GET "${json}" pairwise_can_reach_alpha)
string(JSON min_n GET "${json}" min_pairs_pairwise)
if(NOT can STREQUAL "OFF" OR NOT min_n EQUAL 6)
  message(FATAL_ERROR "floor: can ${can}, min N ${min_n}")
endif()
message(STATUS "preylab stats: all CLI checks passed")
