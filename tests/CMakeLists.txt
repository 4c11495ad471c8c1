find_package(GTest REQUIRED)
include(GoogleTest)

# nmmkit_test(<name> <sources...> LIBS <libs...> [COST <n>] [LABEL <label>]): one GoogleTest
# executable; its tests carry the label <label>, <name> when none is given.
# COST: ctest starts costly tests first, so a long one does not run alone at the end of
# a parallel run (a fresh build has no timing data yet).
function(nmmkit_test name)
  cmake_parse_arguments(T "" "COST;LABEL" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main nmmkit_warnings)
  target_compile_definitions(${name} PRIVATE NMMKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  if(NOT T_LABEL)
    set(T_LABEL ${name})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${T_LABEL} COST ${T_COST})
endfunction()

file(GLOB test_dirs CONFIGURE_DEPENDS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
# NMMKIT_TEST_DIRS (e.g. "geometry;nmm") limits the build to some test folders.
set(NMMKIT_TEST_DIRS "" CACHE STRING "test folders to build (empty: all)")
foreach(d ${test_dirs})
  get_filename_component(dir_name ${d} NAME)
  if(NMMKIT_TEST_DIRS AND NOT dir_name IN_LIST NMMKIT_TEST_DIRS)
    continue()
  endif()
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
