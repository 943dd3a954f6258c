// A free elastic block with random velocities and a spin (2D and 3D).
// - Linear momentum is conserved to round-off (pairwise antisymmetric forces).
// - With the corrected kernel gradient and no artificial stress, angular
//   momentum is conserved to round-off as well (sum_j V_j C grad W (x_j-x_i)^T
//   = I makes the stress torque vanish). Plain SPH does not conserve it; its
//   drift is printed, not asserted.
// - Total energy (kinetic + internal, viscous heating included) drifts less
//   than 1e-3.

#include <crater/app/driver.h>

#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  for (const std::string dim : {"2", "3"})
    for (const bool corrected : {false, true})
      {
        std::ostringstream                               log;
        std::vector<std::pair<std::string, std::string>> set
          = {{"Run/Geometry", dim == "2" ? "plane strain" : "3D"},
             {"Run/Output directory", "out_" + dim + (corrected ? "c" : "")},
             {"SPH/Kernel gradient correction", corrected ? "true" : "false"},
             {"SPH/Artificial stress", corrected ? "false" : "true"}};
        // The file's motion in the plane: a 2D run refuses the components
        // it would drop.
        if (dim == "2")
          set.insert(set.end(),
                     {{"Block/Initial velocity", "1, -2"},
                      {"Block/Initial angular velocity", "0, 0, 3e6"}});
        const auto s = crater::run_file(prm_file("verification/free_block.prm"),
                                        set,
                                        log,
                                        {true});
        const std::string what
          = dim + "D " + (corrected ? "corrected" : "plain") + ": ";
        const double dp = s.number("momentum_change_relative");
        const double dl = s.number("angular_momentum_change_relative");
        const double de = s.number("energy_drift_relative");
        check(what + "linear momentum conserved to 1e-12", dp < 1e-12, num(dp));
        if (corrected)
          check(what + "angular momentum conserved to 1e-12",
                dl < 1e-12,
                num(dl));
        else
          std::cout << what << "angular momentum change (relative) " << dl
                    << " (not conserved by plain SPH)" << std::endl;
        check(what + "total energy drift below 1e-3",
              std::abs(de) < 1e-3,
              num(de));
        check(what + "ran more than 100 steps", s.number("n_steps") > 100);
      }
  return finish();
}
