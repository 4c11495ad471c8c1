# fuzz_deck: libFuzzer over load_deck and the model build (fuzz/README.md). The whole
# project is compiled with -fsanitize=address,undefined,fuzzer-no-link by
# scripts/fuzz.sh; only this target links the fuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NMMKIT_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()
add_executable(fuzz_deck fuzz_deck.cpp)
target_link_libraries(fuzz_deck PRIVATE nmmkit_io nmmkit_warnings)
target_compile_options(fuzz_deck PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_deck PRIVATE -fsanitize=fuzzer)
