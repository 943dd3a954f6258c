# crater: single-particle erosion of optical glass (SPH glass + deal.II impactor).
cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 QUIET
  HINTS ${deal.II_DIR} ${DEAL_II_DIR} ../ ../../ $ENV{DEAL_II_DIR})
if(NOT ${deal.II_FOUND})
  message(FATAL_ERROR "\n*** crater needs deal.II 9.4 or newer. On Debian 12: "
    "apt-get install libdeal.ii-dev (or run scripts/setup). Otherwise pass "
    "-DDEAL_II_DIR=/path/to/deal.II. ***\n")
endif()

# What the code uses of deal.II's optional features: MPI (the launcher and
# the rank check; the tests' mpirun variants) and HDF5 (checkpoints, through
# the HDF5 library deal.II links). Refuse a deal.II without them now rather
# than at the first call that needs them.
foreach(_feature MPI HDF5)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR "\n*** crater needs deal.II configured with "
      "DEAL_II_WITH_${_feature}=ON; this deal.II (${DEAL_II_PATH}) has it OFF. "
      "Debian's libdeal.ii-dev has it. ***\n")
  endif()
endforeach()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release" FORCE)
endif()

deal_ii_initialize_cached_variables()
project(crater LANGUAGES CXX)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
# summary.json (Debian: nlohmann-json3-dev).
find_package(nlohmann_json 3.2 REQUIRED)

option(CRATER_NATIVE "Compile for this machine's processor (-march=native)" ON)

file(GLOB_RECURSE CRATER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*.cc)
list(REMOVE_ITEM CRATER_SOURCES ${CMAKE_SOURCE_DIR}/source/main.cc)

add_library(crater-core SHARED ${CRATER_SOURCES})
target_include_directories(crater-core PUBLIC ${CMAKE_SOURCE_DIR}/include)
deal_ii_setup_target(crater-core)
target_link_libraries(crater-core Eigen3::Eigen OpenMP::OpenMP_CXX
  nlohmann_json::nlohmann_json)
target_compile_definitions(crater-core PUBLIC
  CRATER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(CRATER_NATIVE)
  target_compile_options(crater-core PUBLIC -march=native)
endif()
# The pair loops gain from -O3 (vectorised fixed-size loops) over deal.II's -O2.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set_source_files_properties(${CMAKE_SOURCE_DIR}/source/sph/solver.cc
    PROPERTIES COMPILE_OPTIONS "-O3")
  # The kernel's vectorised square roots (source/sph/kernel.cc).
  set_source_files_properties(${CMAKE_SOURCE_DIR}/source/sph/kernel.cc
    PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
endif()

# GCC 12 warns falsely (-W[maybe-]uninitialized inside avx512fintrin.h, GCC
# bug 105593) on Eigen's SelfAdjointEigenSolver with -march=native.
set_source_files_properties(${CMAKE_SOURCE_DIR}/source/analysis/cracks.cc
  PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-uninitialized")

add_executable(crater ${CMAKE_SOURCE_DIR}/source/main.cc)
deal_ii_setup_target(crater)
target_link_libraries(crater crater-core)

# Benchmarks: programs that print figures (doc/benchmarks.md), never tests.
add_executable(crater-benchmark-block ${CMAKE_SOURCE_DIR}/benchmarks/block.cc)
deal_ii_setup_target(crater-benchmark-block)
target_link_libraries(crater-benchmark-block crater-core)

# The fuzz driver of the parameter front end (doc/robustness.md).
add_executable(crater-fuzz ${CMAKE_SOURCE_DIR}/tools/fuzz.cc)
deal_ii_setup_target(crater-fuzz)
target_link_libraries(crater-fuzz crater-core)

enable_testing()
add_subdirectory(tests)
