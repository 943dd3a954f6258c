// Absorbing boundary (Lysmer-Kuhlemeyer dashpots on the outer particle
// layer; prm/verification/absorbing_column.prm): a 2D column of elastic K9
// glass in uniaxial strain, L = 20 um, moving at 1 m/s onto an absorbing
// bottom. For a matched dashpot the column behaves as if it met an endless
// column at rest:
// - during the first transit the absorbed energy is c_L t / (2 L) of the
//   initial kinetic energy (checked at t = L / (2 c_L), within 3%;
//   measured 0.9%);
// - after two transits the column is at rest: less than 2% of the energy
//   stays (measured 1.2%, mostly artificial-viscosity heat of the fronts),
//   and the momentum has left (99%);
// - the energy balance including the absorbed work closes within 1e-3;
// - with the bottom fixed instead, the column keeps more than 95% of its
//   energy (it bounces): the dashpots, not the numerics, remove it.

#include <crater/app/driver.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

namespace
{
  /** Column @p name of the time-series row closest to @p t; @p t_row: its
   * time. */
  double
  value_at(const std::string &dir,
           const std::string &name,
           const double       t,
           double            &t_row)
  {
    const auto   ts   = time_series(dir);
    const auto  &time = ts.at("time_s");
    const auto  &col  = ts.at(name);
    unsigned int best = 0;
    for (unsigned int k = 1; k < time.size(); ++k)
      if (std::abs(time[k] - t) < std::abs(time[best] - t))
        best = k;
    t_row = time[best];
    return col[best];
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  const std::string file = prm_file("verification/absorbing_column.prm");
  const auto        s    = crater::run_file(file,
                                  {{"Run/Output directory", "absorbing"}},
                                  log,
                                  {true});
  const double      E0   = s.number("initial_total_energy_J");
  const double      L = 20e-6, rho = 2530, E = 74.56e9, nu = 0.2263;
  const double cl = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho);
  const double t1 = 0.5 * L / cl;
  double       t_row = 0;
  const double absorbed1
    = value_at("absorbing", "absorbed_energy_J", t1, t_row) / E0;
  check_relative("absorbed energy at L/(2 c_L) = c_L t / (2 L)",
                 absorbed1,
                 cl * t_row / (2 * L),
                 0.03);
  const double left
    = (s.number("final_kinetic_energy_J") + s.number("final_internal_energy_J"))
      / E0;
  check("after two transits less than 2% of the energy stays",
        left < 0.02,
        num(left));
  check("the momentum has left (99%)",
        s.number("momentum_change_relative") > 0.99,
        num(s.number("momentum_change_relative")));
  check("energy balance with the absorbed work within 1e-3",
        std::abs(s.number("energy_drift_relative")) < 1e-3,
        num(s.number("energy_drift_relative")));
  std::cout << "absorbing: absorbed at L/(2c) " << absorbed1 << " (theory "
            << cl * t_row / (2 * L) << "), energy left " << left << std::endl;

  const auto   f = crater::run_file(file,
                                  {{"Run/Output directory", "fixed"},
                                     {"Block/Absorbing faces", ""},
                                     {"Block/Fixed faces", "y-"}},
                                  log,
                                  {true});
  const double kept
    = (f.number("final_kinetic_energy_J") + f.number("final_internal_energy_J"))
      / f.number("initial_total_energy_J");
  check("a fixed bottom keeps more than 95% of the energy",
        kept > 0.95,
        num(kept));
  std::cout << "fixed: energy kept " << kept << std::endl;
  return finish();
}
