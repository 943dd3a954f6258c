// Colliding rubber rings (Gray, Monaghan & Swift 2001). No closed form: with
// artificial stress the rings must rebound intact with total-energy drift
// below 2%; without it the tensile instability must break them up. Both
// outcomes are asserted, since where the method fails is part of what users
// must know.

#include <crater/app/driver.h>

#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  const auto with = crater::run_file(prm_file("verification/rings.prm"),
                                     {{"Run/Output directory", "with"},
                                      {"Run/Output interval", "0"}},
                                     log,
                                     {true});
  std::cout << "with artificial stress: largest piece fraction "
            << with.number("largest_piece_fraction") << ", energy drift "
            << with.number("energy_drift_relative") << ", centre distance min "
            << with.number("min_centre_distance_m") << " final "
            << with.number("final_centre_distance_m") << std::endl;
  check("with artificial stress: rings rebound", with.flag("rebounded"));
  check("with artificial stress: rings intact", with.flag("intact"));
  check("with artificial stress: |energy drift| < 2%",
        std::abs(with.number("energy_drift_relative")) < 0.02);

  const auto without
    = crater::run_file(prm_file("verification/rings_no_artificial_stress.prm"),
                       {{"Run/Output directory", "without"},
                        {"Run/Output interval", "0"}},
                       log,
                       {true});
  std::cout << "without artificial stress: largest piece fraction "
            << without.number("largest_piece_fraction") << ", pieces "
            << without.number("ring_pieces") << std::endl;
  check("without artificial stress: rings break up", !without.flag("intact"));
  return finish();
}
