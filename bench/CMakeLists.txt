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
if(NMMKIT_BUILD_TESTS)
  add_test(NAME bench_static_scaling_small COMMAND static_scaling --small)
  add_test(NAME bench_dynamic_step_small COMMAND dynamic_step --small)
  add_test(NAME bench_pnmm_step_small COMMAND pnmm_step --small)
  set_tests_properties(bench_static_scaling_small bench_dynamic_step_small bench_pnmm_step_small
                       PROPERTIES LABELS bench TIMEOUT 300)
endif()
