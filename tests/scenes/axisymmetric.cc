// The axisymmetric model (Run/Geometry = axisymmetric; doc/theory.md):
// - the breathing mode of a long elastic cylinder (prm/verification/
//   breathing_cylinder.prm, 40 particles across the radius): period within
//   1% of 2 pi a / (x c_L), x J0(x) = (1 - 2 nu) / (1 - nu) J1(x); the
//   same at 20 and 80 particles (the error is the kernel's, as the
//   plane-strain wave speed's, not the axis's);
// - a free elastic cylinder on the axis with a random velocity field: its
//   momentum along the axis kept to round-off (1e-12 of sum m |v|) and its
//   energy within 1% over 1 ns (artificial viscosity takes some);
// - Hertz (prm/verification/hertz_*_axisymmetric.prm, dx = a/5, block
//   24 a): maximum approach, maximum force and contact duration each within
//   2% of Hertz for the rigid and the deformable sphere; the sphere's
//   momentum change equals the contact impulse; energy within 1e-4;
// - the deformable sphere again with contact elements of 4 spacings
//   (Impactor/Contact element size = 4): the impactor's and the contact's
//   step candidates rise above SPH's, the run takes at least 1.5 times fewer
//   steps, and approach, force and duration stay within 0.5% of the default
//   run's (the remedy for the impactor shortening the shared step).

#include <crater/app/driver.h>

#include <cmath>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;

  for (const std::string dx : {"5e-7", "2.5e-7", "1.25e-7"})
    {
      const auto s
        = crater::run_file(prm_file("verification/breathing_cylinder.prm"),
                           {{"Run/Output directory", "breathing_" + dx},
                            {"SPH/Particle spacing", dx}},
                           log,
                           {true});
      check_relative("breathing cylinder, dx = " + dx
                       + " m: period vs closed form",
                     s.number("period_s"),
                     s.number("theory_period_s"),
                     0.01);
    }

  {
    const auto s
      = crater::run_file(prm_file("verification/free_block.prm"),
                         {{"Run/Geometry", "axisymmetric"},
                          {"Run/Output directory", "free_cylinder"},
                          {"Block/Symmetry planes", "x=0"},
                          {"Block/Initial velocity", "0, 1, 0"},
                          {"Block/Initial angular velocity", "0, 0, 0"}},
                         log,
                         {true});
    check("free cylinder: momentum along the axis kept to 1e-12",
          s.number("momentum_change_relative") < 1e-12,
          num(s.number("momentum_change_relative")));
    check("free cylinder: energy kept within 1%",
          std::abs(s.number("energy_drift_relative")) < 0.01,
          num(s.number("energy_drift_relative")));
  }

  for (const std::string type : {"rigid", "deformable"})
    {
      const auto s
        = crater::run_file(prm_file("verification/hertz_" + type
                                    + "_axisymmetric.prm"),
                           {{"Run/Output directory", "hertz_" + type}},
                           log,
                           {true});
      const std::string t = "Hertz, " + type + ": ";
      check_relative(t + "max approach",
                     s.number("max_approach_m"),
                     s.number("theory_hertz_max_approach_m"),
                     0.02);
      check_relative(t + "max contact force",
                     s.number("max_contact_force_N"),
                     s.number("theory_hertz_max_force_N"),
                     0.02);
      check_relative(t + "contact duration",
                     s.number("contact_duration_s"),
                     s.number("theory_hertz_contact_time_s"),
                     0.02);
      check_relative(t + "momentum lost by the sphere = contact impulse",
                     s.number("impactor_normal_momentum_change_N_s"),
                     s.number("contact_normal_impulse_N_s"),
                     1e-6);
      check(t + "energy kept within 1e-4",
            std::abs(s.number("energy_error_relative")) < 1e-4,
            num(s.number("energy_error_relative")));
      std::cout << type << ": " << s.number("n_particles") << " particles, "
                << s.number("n_steps") << " steps, " << s.number("wall_time_s")
                << " s" << std::endl;
      if (type != "deformable")
        continue;
      const auto c
        = crater::run_file(prm_file("verification/hertz_deformable_"
                                    "axisymmetric.prm"),
                           {{"Run/Output directory", "hertz_coarse_contact"},
                            {"Impactor/Contact element size", "4"}},
                           log,
                           {true});
      const std::string u = "Hertz, contact elements of 4 spacings: ";
      for (const char *key :
           {"max_approach_m", "max_contact_force_N", "contact_duration_s"})
        check_relative(u + key + " against the default mesh's",
                       c.number(key),
                       s.number(key),
                       0.005);
      const double gain = s.number("n_steps") / c.number("n_steps");
      check(u + "at least 1.5 times fewer steps",
            gain >= 1.5,
            num(s.number("n_steps")) + " / " + num(c.number("n_steps")) + " = "
              + num(gain));
      std::cout << "contact elements of 4 spacings: " << c.number("n_steps")
                << " steps, " << c.number("wall_time_s") << " s" << std::endl;
    }
  return finish();
}
