// Oblique impact (45 deg, 7.07 m/s, so 5 m/s normal) of the rigid 12.8 um
// sphere on elastic glass (prm/verification/hertz_rigid.prm, coarse: dx =
// a/3, block 5a, half symmetry about y = 0):
// - without friction the tangential velocity is kept (1e-3) and no spin
//   appears: the contact force is normal to the surface;
// - with Coulomb friction mu = 0.3 the tangential impulse is at most mu
//   times the normal impulse (Coulomb's bound; measured 0.23 of it), the
//   sphere spins forward (omega_y > 0), and the energy balance with the
//   friction work closes within 1e-3 (measured 2e-5).

#include <crater/app/driver.h>

#include <cmath>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

namespace
{
  /** Final tangential velocity and spin, from the last time-series row. */
  void
  final_motion(const std::string &dir, double &vx, double &wy)
  {
    const auto ts = time_series(dir);
    vx            = ts.at("impactor_velocity_x_m_per_s").back();
    wy            = ts.at("impactor_angular_velocity_y_rad_per_s").back();
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  const double                             v_t = 5.0;
  for (const std::string mu : {"0", "0.3"})
    {
      const std::string dir = "mu_" + mu;
      const auto        s
        = crater::run_file(prm_file("verification/hertz_rigid.prm"),
                           {{"Run/Output directory", dir},
                            {"Run/Time series interval", "1"},
                            {"Impact/Particles per contact radius", "3"},
                            {"Impact/Automatic size", "5"},
                            {"Impactor/Angle", "45"},
                            {"Impactor/Speed", "7.0710678118654755"},
                            {"Contact/Friction coefficient", mu}},
                           log,
                           {true});
      double vx, wy;
      final_motion(dir, vx, wy);
      const double m  = s.number("impactor_mass_kg");
      const double jn = s.number("contact_normal_impulse_N_s");
      const double jt = m * (v_t - vx);
      std::cout << "mu " << mu << ": v_x " << vx << " m/s, omega_y " << wy
                << " rad/s, J_t/J_n " << jt / jn << ", energy error "
                << s.number("energy_error_relative") << std::endl;
      check("mu " + mu + ": energy balance within 1e-3",
            std::abs(s.number("energy_error_relative")) < 1e-3,
            num(s.number("energy_error_relative")));
      if (mu == "0")
        {
          check_relative("mu 0: tangential velocity kept", vx, v_t, 1e-3);
          check("mu 0: no spin (|omega| R < 1e-3 m/s)",
                std::abs(wy) * 6.4e-6 < 1e-3,
                num(wy));
        }
      else
        {
          check("mu 0.3: tangential impulse within Coulomb's bound",
                jt > 0 && jt <= 0.3 * jn * 1.001,
                num(jt / jn));
          check("mu 0.3: the sphere spins forward", wy > 0, num(wy));
          check("mu 0.3: friction did work", s.number("friction_work_J") > 0);
        }
    }
  return finish();
}
