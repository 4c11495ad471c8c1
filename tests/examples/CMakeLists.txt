# The example decks (examples/<case>/deck.lua) as tests, label "examples":
#   example_<case>_check  `nmmkit check` on the deck with its default parameters;
#   example_<case>_run    the deck shortened (coarse -D parameters, well under 10 s),
#                         output in <build>/tests/examples/<case>/;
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

# nmmkit_example(<case> <-D key=value ...>): the three tests of examples/<case>.
function(nmmkit_example case)
  set(deck ${examples_dir}/${case}/deck.lua)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${case})

  add_test(NAME example_${case}_check COMMAND $<TARGET_FILE:nmmkit> check ${deck})
  set_tests_properties(example_${case}_check PROPERTIES LABELS examples TIMEOUT 60)

  add_test(NAME example_${case}_run COMMAND $<TARGET_FILE:nmmkit> run ${deck} --out ${out} ${ARGN})
  set_tests_properties(example_${case}_run PROPERTIES LABELS examples TIMEOUT 60
                       FIXTURES_SETUP example_${case})

  if(examples_plot)
    add_test(NAME example_${case}_plot
             COMMAND ${examples_python} ${examples_dir}/${case}/plot.py ${out} ${out}/figure.png)
    set_tests_properties(example_${case}_plot PROPERTIES LABELS examples TIMEOUT 60
                         FIXTURES_REQUIRED example_${case}
                         ENVIRONMENT "MPLBACKEND=Agg;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mplconfig")
  endif()
endfunction()

nmmkit_example(kirsch -D h=0.1)
nmmkit_example(cantilever -D h=1.5)
nmmkit_example(griffith_crack -D h=0.08)
nmmkit_example(cavern_wave -D h=1.5 -D time=0.004)
nmmkit_example(sliding_block -D time=0.2)
nmmkit_example(spalling_bar -D h=0.025 -D hp=0.025)
nmmkit_example(brazilian_disc -D time=2e-4 -D every=20)
