// Gray, Monaghan & Swift's clamped plate against thin-plate theory
// (T = 0.2541 s) and against PySPH's example (0.2954 s at dx = 0.002, run with
// Vf = 0.01 on a machine of this kind):
// - dx = 0.002 (10 particles across): no worse than PySPH;
// - the same on PySPH's own lattice (11 rows, 1593 particles);
// - dx = 0.001: within 10% of theory, and closer than at dx = 0.002.

#include <crater/app/driver.h>

#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  const double                             pysph_period = 0.2954;
  const auto                               coarse
    = crater::run_file(prm_file("verification/oscillating_plate.prm"),
                       {{"Run/Output directory", "coarse"},
                        {"Run/Output interval", "0"}},
                       log,
                       {true});
  const double T = coarse.number("theory_period_s");
  check_relative("thin-plate theory period 0.2541 s", T, 0.2541, 0.001);
  const double e_coarse = std::abs(coarse.number("period_s") - T) / T;
  std::cout << "dx = 0.002: period " << coarse.number("period_s")
            << " s, error " << e_coarse << "; PySPH " << pysph_period
            << " s, error " << (pysph_period - T) / T << std::endl;
  check("dx = 0.002: period error no worse than PySPH's (+16.3%)",
        e_coarse <= (pysph_period - T) / T);

  const auto pysph_lattice
    = crater::run_file(prm_file("verification/oscillating_plate.prm"),
                       {{"Run/Output directory", "pysph_lattice"},
                        {"Run/Output interval", "0"},
                        {"Oscillating plate/Lattice", "PySPH"}},
                       log,
                       {true});
  std::cout << "PySPH lattice: " << pysph_lattice.number("n_particles")
            << " particles, period " << pysph_lattice.number("period_s") << " s"
            << std::endl;
  check("PySPH lattice has PySPH's 1593 particles",
        pysph_lattice.number("n_particles") == 1593);
  check("PySPH lattice: period error no worse than PySPH's",
        std::abs(pysph_lattice.number("period_s") - T) <= pysph_period - T);

  const auto fine
    = crater::run_file(prm_file("verification/oscillating_plate_fine.prm"),
                       {{"Run/Output directory", "fine"},
                        {"Run/Output interval", "0"}},
                       log,
                       {true});
  const double e_fine = std::abs(fine.number("period_s") - T) / T;
  std::cout << "dx = 0.001: period " << fine.number("period_s") << " s, error "
            << e_fine << std::endl;
  check_relative("dx = 0.001: period", fine.number("period_s"), T, 0.10);
  check("error shrinks from dx = 0.002 to dx = 0.001", e_fine < e_coarse);
  check("energy drift below 1% (both spacings)",
        std::abs(coarse.number("energy_drift_relative")) < 0.01
          && std::abs(fine.number("energy_drift_relative")) < 0.01);
  return finish();
}
