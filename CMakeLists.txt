cmake_minimum_required(VERSION 3.20)
project(nmmkit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Developer build: optimised with debug info, warnings as errors on our own code.
set(CMAKE_CXX_FLAGS_DEVELOPER "-O2 -g" CACHE STRING "" FORCE)
option(NMMKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NMMKIT_BUILD_TESTS "Build the tests" ON)
option(NMMKIT_BUILD_BENCH "Build the benchmarks" ON)
# The libFuzzer harness over the deck reader and the model build (fuzz/README.md): a
# separate clang build with the sanitizers, run by scripts/fuzz.sh; never part of CI.
option(NMMKIT_FUZZ "Build the fuzz harness (clang only)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(Lua 5.4 EXACT REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
# Threads for the element, particle and link loops (GCC's libgomp).
find_package(OpenMP REQUIRED COMPONENTS CXX)

# Flags for our own targets only (third-party headers are included as SYSTEM).
add_library(nmmkit_warnings INTERFACE)
target_compile_options(nmmkit_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  $<$<CONFIG:Developer>:-Werror>)
if(NMMKIT_SANITIZE)
  # GCC 12 under the sanitizers reports false "maybe uninitialized" inside CGAL headers.
  target_compile_options(nmmkit_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -Wno-maybe-uninitialized)
  target_link_options(nmmkit_warnings INTERFACE -fsanitize=address,undefined)
endif()

# One library per layer; each links only the layers below it:
#   app -> io -> coupling -> pnmm -> nmm -> geometry
function(nmmkit_layer name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(nmmkit_${name} STATIC ${srcs})
  target_include_directories(nmmkit_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(nmmkit_${name} PRIVATE nmmkit_warnings)
endfunction()

nmmkit_layer(geometry)
target_link_libraries(nmmkit_geometry PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL)

nmmkit_layer(nmm)
target_include_directories(nmmkit_nmm SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(nmmkit_nmm PUBLIC nmmkit_geometry
  PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} ${CMAKE_DL_LIBS})

nmmkit_layer(pnmm)
target_link_libraries(nmmkit_pnmm PUBLIC nmmkit_nmm)

nmmkit_layer(coupling)
target_link_libraries(nmmkit_coupling PUBLIC nmmkit_pnmm OpenMP::OpenMP_CXX)

nmmkit_layer(io)
target_include_directories(nmmkit_io SYSTEM PRIVATE ${LUA_INCLUDE_DIR})
target_link_libraries(nmmkit_io PUBLIC nmmkit_coupling
  PRIVATE ${LUA_LIBRARIES} ${VTK_LIBRARIES} fmt::fmt)
target_compile_definitions(nmmkit_io PRIVATE NMMKIT_VERSION="${PROJECT_VERSION}")

add_executable(nmmkit app/main.cpp)
target_link_libraries(nmmkit PRIVATE nmmkit_io CLI11::CLI11 spdlog::spdlog fmt::fmt nmmkit_warnings)
target_compile_definitions(nmmkit PRIVATE NMMKIT_VERSION="${PROJECT_VERSION}")

if(NMMKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NMMKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(NMMKIT_FUZZ)
  add_subdirectory(fuzz)
endif()
