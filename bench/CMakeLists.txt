add_executable(static_scaling static_scaling.cpp)
target_link_libraries(static_scaling PRIVATE nmmkit_io nmmkit_warnings)
target_compile_definitions(static_scaling PRIVATE NMMKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(dynamic_step dynamic_step.cpp)
target_link_libraries(dynamic_step PRIVATE nmmkit_io nmmkit_warnings)
target_compile_definitions(dynamic_step PRIVATE NMMKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(pnmm_step pnmm_step.cpp)
target_link_libraries(pnmm_step PRIVATE nmmkit_io nmmkit_warnings)

# Smoke runs of the benchmarks on small sizes, so CI notices when one breaks; the full
# sizes are for a person to run (see each file's header).
# Each must exit with status 0 and print its tables: check_table.sh counts the lines that
# match a data row (numbers only where numbers belong: a nan or an empty table fails).
if(NMMKIT_BUILD_TESTS)
  set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_table.sh)
  set(n "[0-9]+(\\.[0-9]+)?(e[-+]?[0-9]+)?")  # a printed number
  # Two sizes, each a row: dofs, cut triangles and 9 timings / ratios.
  add_test(NAME bench_static_scaling_small
           COMMAND bash ${check} "^ +[0-9]+ +[0-9]+( +${n}){9}$" 2 -- $<TARGET_FILE:static_scaling> --small)
  # Newmark step vs bare solve: a row per mass; the cavern: a row per scheme, the ratio.
  add_test(NAME bench_dynamic_step_small
           COMMAND bash ${check} "^ +[0-9]+ (consistent|lumped) +[0-9]+x[0-9]+( +${n}){7}$" 2
                   "^(newmark consistent|explicit) +[0-9]+( +${n}){8}$" 2
                   "^explicit / newmark wall time per simulated ms: ${n}$" 1
                   -- $<TARGET_FILE:dynamic_step> --small)
  # The per-step table (one size), the detail and the explicit-step tables (a row each, of
  # the same shape), the topology table (k = 10, 100, 1000).
  add_test(NAME bench_pnmm_step_small
           COMMAND bash ${check} "^ +[0-9]+ +[0-9]+ +[0-9]+( +${n}){16}$" 1 "^ +[0-9]+ +[0-9]+( +${n}){7}$" 2
                   "^ +[0-9]+ +(10|100|1000) +[0-9]+/ +[0-9]+/ +[0-9]+( +${n}){6}$" 3
                   -- $<TARGET_FILE:pnmm_step> --small)
  set_tests_properties(bench_static_scaling_small bench_dynamic_step_small bench_pnmm_step_small
                       PROPERTIES LABELS bench TIMEOUT 300)
endif()
