// JH-2 point checks with the K9 glass constants of Cao et al. 2021, Table 1
// (numbers from shared/reference/validation-targets.md, each recomputed from
// the formulas in the comments):
// - HEL consistency: HEL = P(mu) + 4/3 G mu/(1+mu) -> mu_HEL = 0.08079,
//   P(mu_HEL) = 2.920 GPa = PHEL; sigma_HEL = 1.5 (HEL - PHEL) = 4.545 GPa.
// - EOS tangent K1 + 2 K2 mu + 3 K3 mu^2 > 0, minimum 23.5 GPa at mu = 0.159.
// - Strengths A (P*+T*)^N sigma_HEL and B P*^M sigma_HEL, fracture strain
//   D1 (P*+T*)^D2 at p = 0, 1, 2.92, 5 GPa.
// - Uniaxial strain at rate factor 1: yield onset at mu 0.07314, p 2.696 GPa,
//   sigma_eq 4.144 GPa, axial 5.459 GPa; at 1e5/s the onset is the HEL.
// - Hydrostatic compression follows the EOS to 1e-10, no damage.
// - Bulking at mu = 0.07314, beta = 1: D 0->1 releases 9.33e7 Pa and gives
//   dP = 1.095 GPa; D 0->0.5 gives 0.805 GPa.
// - Tension: the point fails at -T; failed material carries no tension and
//   only the fractured strength in compression.
// - Nonlocal damage (Damage length > 0): in a uniform field the local
//   damage history, one step later; with undamaged neighbours none.

#include <crater/base/input.h>
#include <crater/material/jh2.h>

#include <sstream>

#include "../tests.h"

using namespace crater_tests;
using crater::material::JH2;
using crater::material::PointState;

namespace
{
  const double GPa = 1e9;

  /** Drive uniaxial compressive strain at @p rate until plastic flow. */
  PointState
  uniaxial_onset(const JH2 &m, const double rate, double &mu_onset)
  {
    PointState      s;
    const double    de = 1e-6, dt = de / rate;
    double          eps = 0;
    Eigen::Matrix3d L   = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 200000; ++i)
      {
        // F_xx = 1 - eps: L_xx = -rate / F_xx at mid-step.
        L(0, 0) = -rate / (1 - eps - 0.5 * de);
        eps += de;
        const double rho = m.reference_density() / (1 - eps);
        m.update(s, L, rho, dt);
        if (s.plastic_strain > 0)
          {
            mu_onset = rho / m.reference_density() - 1;
            return s;
          }
      }
    return s;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const crater::material::JH2Constants     k;
  const JH2                                m(k);

  check_relative("mu_HEL = 0.08079", m.mu_hel(), 0.08079, 0.001);
  check_relative("P(mu_HEL) = 2.920 GPa",
                 m.eos_pressure(m.mu_hel()),
                 2.920 * GPa,
                 0.001);
  check_relative("sigma_HEL = 4.545 GPa", m.sigma_hel(), 4.545 * GPa, 0.0005);
  {
    double worst = 1e300, at = 0;
    for (int i = 1; i <= 100000; ++i)
      if (m.eos_tangent(i * 1e-5) < worst)
        {
          worst = m.eos_tangent(i * 1e-5);
          at    = i * 1e-5;
        }
    check_relative("EOS tangent minimum 23.5 GPa", worst, 23.5 * GPa, 0.005);
    check_relative("... at mu = 0.159", at, 0.159, 0.005);
    std::ostringstream log;
    crater::material::check_jh2_constants(k, log);
    check("Table 1 set passes the start-up check without warning",
          log.str().empty(),
          log.str());
  }

  const double p[4]  = {0, 1, 2.92, 5};
  const double si[4] = {0.430, 2.063, 4.393, 6.543};
  const double sf[4] = {0, 0.275, 0.400, 0.483};
  const double ef[4] = {0.00425, 0.0240, 0.0553, 0.0859};
  for (int i = 0; i < 4; ++i)
    {
      const std::string at = " at p = " + num(p[i]) + " GPa";
      check_relative("intact strength" + at,
                     m.intact_strength(p[i] * GPa),
                     si[i] * GPa,
                     0.002);
      if (sf[i] > 0)
        check_relative("fractured strength" + at,
                       m.fractured_strength(p[i] * GPa),
                       sf[i] * GPa,
                       0.003);
      else
        check("fractured strength" + at + " is 0",
              m.fractured_strength(0) == 0);
      check_relative("fracture strain" + at,
                     m.fracture_strain(p[i] * GPa),
                     ef[i],
                     0.003);
    }

  // Uniaxial strain, rate factor 1 (rate below EPS0 = 1/s).
  {
    double       mu  = 0;
    const auto   s   = uniaxial_onset(m, 0.5, mu);
    const double seq = std::sqrt(1.5 * s.S.cwiseProduct(s.S).sum());
    check_relative("uniaxial onset: mu = 0.07314", mu, 0.07314, 0.005);
    check_relative("uniaxial onset: p = 2.696 GPa",
                   s.pressure,
                   2.696 * GPa,
                   0.005);
    check_relative("uniaxial onset: sigma_eq = 4.144 GPa",
                   seq,
                   4.144 * GPa,
                   0.005);
    check_relative("uniaxial onset: axial stress 5.459 GPa",
                   s.pressure - s.S(0, 0),
                   5.459 * GPa,
                   0.005);
  }
  {
    double     mu = 0;
    const auto s  = uniaxial_onset(m, 1e5, mu);
    check_relative("uniaxial onset at 1e5/s: axial stress = HEL 5.95 GPa",
                   s.pressure - s.S(0, 0),
                   5.95 * GPa,
                   0.005);
  }

  // Hydrostatic compression to mu = 0.2: pure EOS, no deviator, no damage.
  {
    PointState      s;
    const double    rate = 1e3, de = 1e-5, dt = de / rate;
    Eigen::Matrix3d L   = -rate * Eigen::Matrix3d::Identity();
    double          eps = 0, worst = 0;
    bool            clean = true;
    while (true)
      {
        eps += de;
        const double J   = std::pow(1 - eps, 3);
        const double rho = m.reference_density() / J;
        const double mu  = rho / m.reference_density() - 1;
        if (mu > 0.2)
          break;
        m.update(s, L, rho, dt);
        worst = std::max(worst,
                         std::abs(s.pressure - m.eos_pressure(mu))
                           / m.eos_pressure(mu));
        clean = clean && s.damage == 0 && s.plastic_strain == 0
                && s.S.norm() < 1e-6;
      }
    check("hydrostatic: pressure follows the EOS to 1e-10",
          worst < 1e-10,
          num(worst));
    check("hydrostatic: no damage, no plastic strain, no deviator", clean);
  }

  // Bulking step at mu = 0.07314.
  {
    const double mu = 0.07314;
    const double pp = m.eos_pressure(mu);
    const double U0 = std::pow(m.strength(pp, 0), 2) / (6 * k.G);
    const double U1 = std::pow(m.strength(pp, 1), 2) / (6 * k.G);
    const double Uh = std::pow(m.strength(pp, 0.5), 2) / (6 * k.G);
    check_relative("bulking: energy released D 0->1 = 9.33e7 Pa",
                   U0 - U1,
                   9.33e7,
                   0.005);
    check_relative("bulking: dP for D 0->1 = 1.095 GPa",
                   m.bulking_pressure(mu, 0, U0 - U1),
                   1.095 * GPa,
                   0.005);
    check_relative("bulking: dP for D 0->0.5 = 0.805 GPa",
                   m.bulking_pressure(mu, 0, U0 - Uh),
                   0.805 * GPa,
                   0.005);
  }

  // Tension: hydrostatic expansion until failure, then more expansion and
  // a shear test in compression.
  {
    PointState      s;
    const double    rate = 0.5, de = 1e-7, dt = de / rate;
    Eigen::Matrix3d L   = rate * Eigen::Matrix3d::Identity();
    double          eps = 0, p_min = 0, rho = 0;
    for (int i = 0; i < 100000 && s.damage < 1; ++i)
      {
        eps += de;
        rho = m.reference_density() / std::pow(1 + eps, 3);
        m.update(s, L, rho, dt);
        p_min = std::min(p_min, s.pressure);
      }
    check("tension: the point fails (D = 1)", s.damage == 1.0);
    check_relative("tension: it fails at p = -T = -0.15 GPa",
                   p_min,
                   -0.15 * GPa,
                   0.002);
    rho *= 0.99; // expand further
    m.update(s, L, rho, dt);
    check("tension: failed material carries no tension", s.pressure >= 0);
    // Back into compression at p = 1 GPa, then shear far beyond yield.
    s.bulking_pressure = 0;
    double mu1         = 0;
    {
      double lo = 0, hi = 0.1;
      for (int it = 0; it < 100; ++it)
        ((m.eos_pressure(0.5 * (lo + hi)) > GPa) ? hi : lo) = 0.5 * (lo + hi);
      mu1 = 0.5 * (lo + hi);
    }
    Eigen::Matrix3d Ls = Eigen::Matrix3d::Zero();
    Ls(0, 1) = Ls(1, 0) = 1.0;
    for (int i = 0; i < 100; ++i)
      m.update(s, Ls, m.reference_density() * (1 + mu1), 1e-3);
    const double seq = std::sqrt(1.5 * s.S.cwiseProduct(s.S).sum());
    check_relative(
      "failed material in compression: fractured strength 0.275 GPa at p = 1 GPa",
      seq,
      0.275 * GPa,
      0.003);
  }

  // Nonlocal damage (Damage length > 0) in a uniform field, where the
  // average of the drivers is the point's own: under shear at p = 1 GPa the
  // damage history is the local one up to the lag of one step (a step's
  // increment enters with the next average): within two steps' increments
  // of it at every step; with undamaged neighbours (average 0) the point's
  // driver grows but its damage stays 0.
  {
    auto nl          = k;
    nl.damage_length = 1e-6;
    const JH2  local(k), nonlocal(nl);
    PointState a, b, c;
    double     mu1 = 0;
    {
      double lo = 0, hi = 0.1;
      for (int it = 0; it < 100; ++it)
        ((local.eos_pressure(0.5 * (lo + hi)) > GPa) ? hi : lo)
          = 0.5 * (lo + hi);
      mu1 = 0.5 * (lo + hi);
    }
    const double    rho = local.reference_density() * (1 + mu1);
    Eigen::Matrix3d Ls  = Eigen::Matrix3d::Zero();
    Ls(0, 1) = Ls(1, 0) = 1e5;
    double worst = 0, step = 0;
    for (int i = 0; i < 2000; ++i)
      {
        const double D_old = a.damage;
        local.update(a, Ls, rho, 1e-9);
        step              = std::max(step, a.damage - D_old);
        b.nonlocal_driver = b.damage_driver;
        nonlocal.update(b, Ls, rho, 1e-9);
        worst = std::max(worst, std::abs(b.damage - a.damage));
        nonlocal.update(c, Ls, rho, 1e-9); // nonlocal_driver stays 0
      }
    check("nonlocal damage in a uniform field follows the local history "
          "within two steps' increments (largest difference "
            + num(worst) + ", largest increment " + num(step) + ")",
          worst <= 2 * step && a.damage == 1 && b.damage == 1);
    check("nonlocal damage with undamaged neighbours stays 0 while the "
          "driver grows ("
            + num(c.damage_driver) + ")",
          c.damage == 0 && c.damage_driver > 0.5);
  }

  // Impossible constants are refused with the entry named.
  {
    auto bad = k;
    bad.K2   = -400e9;
    std::ostringstream log;
    bool               refused = false;
    try
      {
        crater::material::check_jh2_constants(bad, log);
      }
    catch (const crater::InputError &e)
      {
        refused = std::string(e.what()).find("JH-2/K2") != std::string::npos;
      }
    check("an EOS with negative tangent is refused naming K2", refused);
    auto off = k;
    off.PHEL = 2.5e9;
    std::ostringstream log2;
    crater::material::check_jh2_constants(off, log2);
    check("an inconsistent HEL/PHEL pair is warned about with both numbers",
          log2.str().find("warning") != std::string::npos
            && log2.str().find("2.5e+09") != std::string::npos);
  }
  return finish();
}
