# The example decks (examples/<case>/deck.lua) as tests, label "examples":
#   example_<case>_check  `nmmkit check` on the deck with its default parameters;
#   example_<case>_clean  removes that run's old output folder (a fixture of the run);
#   example_<case>_run    the deck shortened (coarse -D parameters, well under 10 s),
#                         output in <build>/tests/examples/<case>/;
#   example_<case>_outputs check_outputs.sh on that output (needs the run: a fixture):
#                         summary.json parses, history.csv has its header and at least
#                         <rows> rows (1 for a static-only deck, 2 for a dynamic one),
#                         the .pvd lists frames whose files are there;
#   example_<case>_plot   examples/<case>/plot.py on that output, figure.png next to it
#                         (needs the run: a fixture). Only when /usr/bin/python3 can
#                         import matplotlib; otherwise the plot tests are left out.
# The accuracy against the closed forms is checked by tests/verification; these tests
# keep the decks, their -D parameters and the plot scripts working.
#   ctest -L examples

set(examples_dir ${CMAKE_CURRENT_SOURCE_DIR}/../../examples)
get_filename_component(examples_dir ${examples_dir} ABSOLUTE)

set(examples_python /usr/bin/python3)
execute_process(COMMAND ${examples_python} -c "import matplotlib"
                RESULT_VARIABLE examples_mpl_rc OUTPUT_QUIET ERROR_QUIET)
if(examples_mpl_rc EQUAL 0)
  set(examples_plot ON)
else()
  set(examples_plot OFF)
  message(STATUS "examples: ${examples_python} cannot import matplotlib; the example_*_plot tests are skipped")
endif()

# Figures that read the .vtp frames need /usr/bin/python3 with vtk (python3-vtk9, which
# libvtk9-dev depends on).
execute_process(COMMAND ${examples_python} -c "import vtk"
                RESULT_VARIABLE examples_vtk_rc OUTPUT_QUIET ERROR_QUIET)

# nmmkit_example(<case> <rows> <-D key=value ...>): the tests of examples/<case>; <rows>
# is the least number of history.csv rows its shortened run must write.
function(nmmkit_example case rows)
  set(deck ${examples_dir}/${case}/deck.lua)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${case})

  add_test(NAME example_${case}_check COMMAND $<TARGET_FILE:nmmkit> check ${deck})
  set_tests_properties(example_${case}_check PROPERTIES LABELS examples TIMEOUT 60)

  # The old output goes first (nmmkit run overwrites, it does not empty the folder), so
  # that the output check sees only what this run wrote.
  add_test(NAME example_${case}_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${out})
  set_tests_properties(example_${case}_clean PROPERTIES LABELS examples
                       FIXTURES_SETUP example_${case}_clean)

  add_test(NAME example_${case}_run COMMAND $<TARGET_FILE:nmmkit> run ${deck} --out ${out} ${ARGN})
  set_tests_properties(example_${case}_run PROPERTIES LABELS examples TIMEOUT 60
                       FIXTURES_REQUIRED example_${case}_clean FIXTURES_SETUP example_${case})

  add_test(NAME example_${case}_outputs
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.sh ${out} ${rows})
  set_tests_properties(example_${case}_outputs PROPERTIES LABELS examples TIMEOUT 60
                       FIXTURES_REQUIRED example_${case})

  if(examples_plot)
    add_test(NAME example_${case}_plot
             COMMAND ${examples_python} ${examples_dir}/${case}/plot.py ${out} ${out}/figure.png)
    set_tests_properties(example_${case}_plot PROPERTIES LABELS examples TIMEOUT 60
                         FIXTURES_REQUIRED example_${case}
                         ENVIRONMENT "MPLBACKEND=Agg;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mplconfig")
  endif()
endfunction()

nmmkit_example(kirsch 1 -D h=0.1)
nmmkit_example(cantilever 1 -D h=1.5)
nmmkit_example(griffith_crack 1 -D h=0.08)
nmmkit_example(cavern_wave 2 -D h=1.5 -D time=0.004)
nmmkit_example(sliding_block 2 -D time=0.2)
nmmkit_example(spalling_bar 2 -D h=0.025 -D hp=0.025)
nmmkit_example(brazilian_disc 2 -D time=2e-4 -D every=20)
# The pulse reaches the tunnel wall at 1.9 ms; 2.4 ms sees the first links break. Far-field
# covers of 0.5 m (the default 0.125 m carries the pulse to 0.4 %: ctest Tunnel.*) keep it short.
nmmkit_example(tunnel_rockburst 2 -D size=small -D h=0.5 -D time=2.4e-3)
# -D adaptive=1 (zone.adaptive instead of the drawn zone): the same shortened runs, their
# outputs, and the tunnel's adaptive figure against the drawn run above.
function(adaptive_variant case rows)
  set(name ${case}_adaptive)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_test(NAME example_${name}_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${out})
  set_tests_properties(example_${name}_clean PROPERTIES LABELS examples FIXTURES_SETUP example_${name}_clean)
  add_test(NAME example_${name}_run
           COMMAND $<TARGET_FILE:nmmkit> run ${examples_dir}/${case}/deck.lua --out ${out} -D adaptive=1 ${ARGN})
  set_tests_properties(example_${name}_run PROPERTIES LABELS examples TIMEOUT 60
                       FIXTURES_REQUIRED example_${name}_clean FIXTURES_SETUP example_${name})
  add_test(NAME example_${name}_outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.sh ${out} ${rows})
  set_tests_properties(example_${name}_outputs PROPERTIES LABELS examples TIMEOUT 60
                       FIXTURES_REQUIRED example_${name})
endfunction()
adaptive_variant(brazilian_disc 2 -D time=2e-4 -D every=20)
adaptive_variant(tunnel_rockburst 2 -D size=small -D h=0.5 -D time=2.4e-3)
if(examples_plot AND examples_vtk_rc EQUAL 0)
  add_test(NAME example_tunnel_rockburst_adaptive_plot
           COMMAND ${examples_python} ${examples_dir}/tunnel_rockburst/plot_adaptive.py
                   ${CMAKE_CURRENT_BINARY_DIR}/tunnel_rockburst_adaptive ${CMAKE_CURRENT_BINARY_DIR}/tunnel_rockburst
                   ${CMAKE_CURRENT_BINARY_DIR}/tunnel_rockburst_adaptive/adaptive.png)
  set_tests_properties(example_tunnel_rockburst_adaptive_plot PROPERTIES LABELS examples TIMEOUT 60
                       FIXTURES_REQUIRED "example_tunnel_rockburst_adaptive;example_tunnel_rockburst"
                       ENVIRONMENT "MPLBACKEND=Agg;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mplconfig")
endif()
# scripts/run.sh ends with this burst summary of the run.
add_test(NAME example_tunnel_rockburst_summary
         COMMAND ${examples_python} ${examples_dir}/tunnel_rockburst/summary.py
                 ${CMAKE_CURRENT_BINARY_DIR}/tunnel_rockburst)
set_tests_properties(example_tunnel_rockburst_summary PROPERTIES LABELS examples TIMEOUT 60
                     FIXTURES_REQUIRED example_tunnel_rockburst
                     PASS_REGULAR_EXPRESSION "broken links: [0-9]+ in tension")

# The spall position the spalling bar's README states ("Result"), against
# δ = σt λ / (2 σ0) = 0.100 m within 15 % (the issue's tolerance): check_spall.py measures
# it from the run's cracks and particles .vtp as plot.py does, both the mean distance of
# the first broken links from the free end and the first spall plane (the free-end
# fragment's area / H). The deck's default sizes (hp = h = 0.01 m), run for 130 of the
# full run's 170 steps of dt = hp / c (time = 130 hp / c = 273 µs, so that the steps are
# the full run's): the first links break at 246 µs and the fragments have formed by
# 270 µs; measured +7.6 % and -8.0 %, as the full run (450 links at 0.089-0.126 m,
# plane 0.092 m); about 9 s on 2 cores. Needs /usr/bin/python3 with vtk (python3-vtk9,
# which libvtk9-dev depends on).
# example_<name>: a clean output folder, the spalling bar run to 273 µs with `extra`
# parameters, then check_spall.py on its outputs (15 %), as three chained fixtures.
function(spall_check name)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_test(NAME example_${name}_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${out})
  set_tests_properties(example_${name}_clean PROPERTIES LABELS examples FIXTURES_SETUP example_${name}_clean)
  add_test(NAME example_${name}_run
           COMMAND $<TARGET_FILE:nmmkit> run ${examples_dir}/spalling_bar/deck.lua --out ${out}
                   -D time=2.7320627127990063e-4 -D every=1000 ${ARGN})
  set_tests_properties(example_${name}_run PROPERTIES LABELS examples TIMEOUT 120
                       FIXTURES_REQUIRED example_${name}_clean FIXTURES_SETUP example_${name})
  add_test(NAME example_${name} COMMAND ${examples_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_spall.py ${out} 0.15)
  set_tests_properties(example_${name} PROPERTIES LABELS examples TIMEOUT 60 FIXTURES_REQUIRED example_${name})
endfunction()
if(examples_vtk_rc EQUAL 0)
  spall_check(spalling_bar_spall)
  # The same with the explicit scheme's defaults (-D scheme=explicit: no scheme named, dt
  # the output grid; fracture_damping 0.15): measured -1.5 % and -2.4 %, about 11 s.
  # Without the PNMM elements' damping the ringing behind the pulse's front broke the bar
  # at its loaded end within 9 µs (first links 0.995 m from the free end).
  spall_check(spalling_bar_spall_explicit -D scheme=explicit)
else()
  message(STATUS "examples: ${examples_python} cannot import vtk; example_spalling_bar_spall is skipped")
endif()
