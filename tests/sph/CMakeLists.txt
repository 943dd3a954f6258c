deal_ii_pickup_tests()
crater_unit_tests(kernel symmetry_ghosts lattice)
