// crater: single-particle erosion of optical glass. This file only parses the
// command line; everything else lives in crater-core.
#include <crater/app/driver.h>

#include <deal.II/base/mpi.h>

#include <iostream>
#include <string>
#include <vector>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::vector<std::string>                 arguments(argv + 1, argv + argc);
  return crater::run_application(arguments, std::cout, std::cerr);
}
