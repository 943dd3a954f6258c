// Longitudinal wave speed of the elastic SPH solid (prm/verification/):
// uniaxial strain (2D) within 2% of sqrt((K + 4G/3)/rho) = 5828 m/s, and a thin
// square bar (3D, free faces) within 2% of sqrt(E/rho) = 5429 m/s.

#include <crater/app/driver.h>

#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  {
    const auto s
      = crater::run_file(prm_file(
                           "verification/wave_speed_uniaxial_strain.prm"),
                         {{"Run/Output directory", "uniaxial"}},
                         log,
                         {true});
    check_relative("uniaxial strain: theory sqrt((K+4G/3)/rho) = 5828 m/s",
                   s.number("theory_wave_speed_m_per_s"),
                   5828,
                   0.001);
    check_relative("uniaxial strain: measured speed",
                   s.number("wave_speed_m_per_s"),
                   s.number("theory_wave_speed_m_per_s"),
                   0.02);
  }
  {
    const auto s
      = crater::run_file(prm_file("verification/wave_speed_thin_bar.prm"),
                         {{"Run/Output directory", "thin_bar"}},
                         log,
                         {true});
    check_relative("thin bar: theory sqrt(E/rho) = 5429 m/s",
                   s.number("theory_wave_speed_m_per_s"),
                   5429,
                   0.001);
    check_relative("thin bar: measured speed",
                   s.number("wave_speed_m_per_s"),
                   s.number("theory_wave_speed_m_per_s"),
                   0.02);
  }
  return finish();
}
