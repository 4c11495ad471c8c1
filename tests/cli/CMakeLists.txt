# Decks whose errors need the model (geometry, point location, supports): each must
# fail with the given status, name the deck line, hold the fragment, and write nothing.
#            deck                       status line fragment
set(cases
  "self_intersecting_domain|1|2|crosses or touches itself"
  "zero_length_edge|1|2|has zero length"
  "hole_outside_domain|1|6|lies outside the domain"
  "hole_covers_domain|1|6|covers the whole domain"
  "joint_outside_domain|1|6|lies outside the domain"
  "history_outside_domain|1|7|is outside the domain"
  "history_in_hole|1|8|is outside the domain (or in a hole)"
  "bc_selects_nothing|1|6|selects no boundary segment"
  "bc_area_range|1|6|must be a boundary range"
  "material_not_everywhere|1|5|has no material"
  "explicit_dt_too_large|1|7|is above the critical time step"
  "pnmm_no_strength|1|4|links need a strength: add cohesion"
  "dt_not_a_number|1|8|dt must be a number (s) or \"auto\""
  "no_support|2|7|rigid-body mode"
  "model_too_large|1|5|it cannot be built")
foreach(c ${cases})
  string(REPLACE "|" ";" f "${c}")
  list(GET f 0 deck)
  list(GET f 1 status)
  list(GET f 2 line)
  list(GET f 3 fragment)
  add_test(NAME cli_bad_${deck}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh $<TARGET_FILE:nmmkit>
            tests/cli/bad/${deck}.lua ${status} ${line} "${fragment}"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_bad_${deck} PROPERTIES LABELS cli)
endforeach()

add_test(NAME cli_version COMMAND nmmkit --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "nmmkit ${PROJECT_VERSION}" LABELS cli)
add_test(NAME cli_check COMMAND nmmkit check examples/kirsch/deck.lua -D h=0.2
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_check PROPERTIES PASS_REGULAR_EXPRESSION "ok: [0-9]+ covers" LABELS cli)
# A -D without '=': an input error (status 1, not CLI11's 105 nor a crash), no deck line.
add_test(NAME cli_bad_param
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh $<TARGET_FILE:nmmkit>
          examples/kirsch/deck.lua 1 - "error: -D: expected key=value, got 'novalue'" -D novalue
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_bad_param PROPERTIES LABELS cli)

# Ctrl-C (SIGINT) and SIGTERM stop a run at the end of its step with every output
# consistent and summary.json saying where (tests/cli/interrupt.sh).
foreach(sig INT TERM)
  add_test(NAME cli_stop_on_sig${sig}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.sh $<TARGET_FILE:nmmkit> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/stop_${sig} ${sig})
  set_tests_properties(cli_stop_on_sig${sig} PROPERTIES LABELS cli TIMEOUT 120)
endforeach()

# A run stopped by SIGINT continues from the checkpoint the stop wrote to the same bits
# as the run that was never stopped (tests/cli/interrupt_restart.sh).
add_test(NAME cli_restart_after_sigint
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_restart.sh $<TARGET_FILE:nmmkit> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/restart_after_sigint)
set_tests_properties(cli_restart_after_sigint PROPERTIES LABELS cli TIMEOUT 240 COST 40)
