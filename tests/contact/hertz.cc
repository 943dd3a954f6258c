// Hertz impact of a 12.8 um sphere on elastic K9 glass at 5 m/s
// (prm/verification/hertz_rigid.prm and hertz_deformable.prm: 3D quarter
// model, dx = a/4, block 8a; Johnson, Contact Mechanics, ch. 11).
// - the Hertz numbers the scene reports are those of validation-targets.md
//   (deformable: d_m 52.1 nm, F 2.60 mN, t_c 30.7 ns; within 0.5%);
// - maximum approach, maximum force and contact duration each within 5% of
//   Hertz, for the rigid and for the deformable sphere;
// - the sphere rebounds with a coefficient of restitution above 0.95;
// - the momentum the sphere lost equals the impulse of the contact force
//   (1e-6 relative: equal and opposite forces, the same step rule);
// - the rigid/deformable ratio of maximum approach within 0.02 of Hertz's
//   (E*_def / E*_rigid)^(2/5) = 0.925;
// - the energy of glass + sphere + penalty is kept within 1e-3.
// doc/contact.md has the measured errors and a finer validation run.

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
  double                                   approach[2], modulus[2];
  int                                      k = 0;
  for (const std::string type : {"rigid", "deformable"})
    {
      const auto s
        = crater::run_file(prm_file("verification/hertz_" + type + ".prm"),
                           {{"Run/Output directory", type}},
                           log,
                           {true});
      const std::string t = type + ": ";
      if (type == "deformable")
        {
          check_relative(t + "Hertz max approach 52.1 nm",
                         s.number("theory_hertz_max_approach_m"),
                         52.1e-9,
                         0.005);
          check_relative(t + "Hertz max force 2.60 mN",
                         s.number("theory_hertz_max_force_N"),
                         2.60e-3,
                         0.005);
          check_relative(t + "Hertz contact time 30.7 ns",
                         s.number("theory_hertz_contact_time_s"),
                         30.7e-9,
                         0.005);
        }
      check_relative(t + "max approach vs Hertz",
                     s.number("max_approach_m"),
                     s.number("theory_hertz_max_approach_m"),
                     0.05);
      check_relative(t + "max contact force vs Hertz",
                     s.number("max_contact_force_N"),
                     s.number("theory_hertz_max_force_N"),
                     0.05);
      check_relative(t + "contact duration vs Hertz",
                     s.number("contact_duration_s"),
                     s.number("theory_hertz_contact_time_s"),
                     0.05);
      check(t + "restitution above 0.95",
            s.number("restitution_coefficient") > 0.95,
            num(s.number("restitution_coefficient")));
      check_relative(t + "momentum lost by the sphere = contact impulse",
                     s.number("impactor_normal_momentum_change_N_s"),
                     s.number("contact_normal_impulse_N_s"),
                     1e-6);
      check(t + "energy kept within 1e-3",
            std::abs(s.number("energy_error_relative")) < 1e-3,
            num(s.number("energy_error_relative")));
      check(t + "the run ended by itself after separation",
            s.flag("separated"));
      approach[k] = s.number("max_approach_m");
      modulus[k]  = s.number("theory_hertz_effective_modulus_Pa");
      std::cout << type << ": " << s.number("n_particles") << " particles, "
                << s.number("n_steps") << " steps, " << s.number("wall_time_s")
                << " s" << std::endl;
      ++k;
    }
  const double hertz_ratio = std::pow(modulus[1] / modulus[0], 0.4);
  check_relative("Hertz rigid/deformable approach ratio 0.925",
                 hertz_ratio,
                 0.925,
                 0.002);
  check("rigid/deformable approach ratio within 0.02 of Hertz",
        std::abs(approach[0] / approach[1] - hertz_ratio) < 0.02,
        num(approach[0] / approach[1]) + " vs " + num(hertz_ratio));
  return finish();
}
