add_executable(static_scaling static_scaling.cpp)
target_link_libraries(static_scaling PRIVATE nmmkit_io nmmkit_warnings)
target_compile_definitions(static_scaling PRIVATE NMMKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(dynamic_step dynamic_step.cpp)
target_link_libraries(dynamic_step PRIVATE nmmkit_io nmmkit_warnings)
target_compile_definitions(dynamic_step PRIVATE NMMKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
