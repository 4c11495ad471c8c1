add_executable(static_scaling static_scaling.cpp)
target_link_libraries(static_scaling PRIVATE nmmkit_io nmmkit_warnings)
target_compile_definitions(static_scaling PRIVATE NMMKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
