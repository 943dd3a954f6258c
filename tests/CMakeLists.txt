# Tests run through deal.II's harness: tests/<category>/<name>.cc with
# <name>.output; the file "output" a test writes is compared with numdiff.
set(TEST_LIBRARIES crater-core)
set(TEST_TARGET crater)
# The slowest tests (Hertz, the plate) take 3-5 minutes alone on 2 cores; a
# limit of 20 minutes keeps them from timing out on a loaded machine.
set(TEST_TIME_LIMIT 1200)
# The fast tier, `ctest -L unit` (under a minute with the programs built):
# tests of one piece on data they make, without a scene's time loop. Call
# after deal_ii_pickup_tests() in a category's CMakeLists.txt.
function(crater_unit_tests)
  get_filename_component(_category ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  foreach(_name ${ARGN})
    foreach(_build release debug)
      if(TEST ${_category}/${_name}.${_build})
        set_tests_properties(${_category}/${_name}.${_build}
          PROPERTIES LABELS unit)
      endif()
    endforeach()
  endforeach()
endfunction()

foreach(_category base material sph fem contact analysis scenes mpi)
  add_subdirectory(${_category})
endforeach()
