# Tests run through deal.II's harness: tests/<category>/<name>.cc with
# <name>.output; the file "output" a test writes is compared with numdiff.
set(TEST_LIBRARIES crater-core)
set(TEST_TARGET crater)
foreach(_category base material sph fem contact scenes)
  add_subdirectory(${_category})
endforeach()
