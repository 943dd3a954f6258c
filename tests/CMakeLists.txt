# Tests run through deal.II's harness: tests/<category>/<name>.cc with
# <name>.output; the file "output" a test writes is compared with numdiff.
set(TEST_LIBRARIES crater-core)
set(TEST_TARGET crater)
# The slowest tests (Hertz, the plate) take 3-5 minutes alone on 2 cores; a
# limit of 20 minutes keeps them from timing out on a loaded machine.
set(TEST_TIME_LIMIT 1200)
foreach(_category base material sph fem contact analysis scenes)
  add_subdirectory(${_category})
endforeach()
