#include <crater/base/input.h>
#include <crater/material/elastic.h>
#include <crater/material/jh2.h>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace crater
{
  namespace material
  {
    JH2::JH2(const JH2Constants &constants)
      : k(constants)
      , s_hel(1.5 * (constants.HEL - constants.PHEL))
    {}



    ElasticModuli
    JH2::reference_moduli() const
    {
      const double K = k.K1, G = k.G;
      return {K,
              G,
              9 * K * G / (3 * K + G),
              (3 * K - 2 * G) / (2 * (3 * K + G))};
    }



    double
    JH2::eos_pressure(const double mu) const
    {
      if (mu > 0)
        return mu * (k.K1 + mu * (k.K2 + mu * k.K3));
      return k.K1 * mu;
    }



    double
    JH2::eos_tangent(const double mu) const
    {
      if (mu > 0)
        return k.K1 + mu * (2 * k.K2 + 3 * mu * k.K3);
      return k.K1;
    }



    double
    JH2::rate_factor(const double strain_rate) const
    {
      const double r = strain_rate / k.eps0;
      return r > 1 ? 1.0 + k.C * std::log(r) : 1.0;
    }



    double
    JH2::intact_strength(const double p, const double rf) const
    {
      const double s = std::max(p / k.PHEL + k.T / k.PHEL, 0.0);
      return k.A * std::pow(s, k.N) * rf * s_hel;
    }



    double
    JH2::fractured_strength(const double p, const double rf) const
    {
      const double Ps = std::max(p / k.PHEL, 0.0);
      return std::min(k.B * std::pow(Ps, k.M) * rf, k.SFMAX) * s_hel;
    }



    double
    JH2::strength(const double p, const double D, const double rf) const
    {
      const double si = intact_strength(p, rf);
      const double sf = fractured_strength(p, rf);
      return si - D * (si - sf);
    }



    double
    JH2::fracture_strain(const double p) const
    {
      const double s = p / k.PHEL + k.T / k.PHEL;
      const double e = s > 0 ? k.D1 * std::pow(s, k.D2) : 0.0;
      return std::max(e, k.min_fracture_strain);
    }



    double
    JH2::bulking_pressure(const double mu,
                          const double dP_old,
                          const double dU) const
    {
      const double a = k.K1 * mu + dP_old;
      return -k.K1 * mu + std::sqrt(a * a + 2.0 * k.beta * k.K1 * dU);
    }



    double
    JH2::mu_hel() const
    {
      // f(mu) = P(mu) + 4/3 G mu/(1+mu) - HEL is increasing: bisection.
      double lo = 0, hi = 1;
      for (int it = 0; it < 200; ++it)
        {
          const double mu = 0.5 * (lo + hi);
          const double f
            = eos_pressure(mu) + 4.0 / 3.0 * k.G * mu / (1 + mu) - k.HEL;
          (f > 0 ? hi : lo) = mu;
        }
      return 0.5 * (lo + hi);
    }



    void
    JH2::update(PointState            &s,
                const Eigen::Matrix3d &L,
                const double           rho,
                const double           dt) const
    {
      const double mu = rho / k.rho0 - 1.0;
      if (dt <= 0)
        {
          s.pressure = eos_pressure(mu) + s.bulking_pressure;
          if (k.tensile_cutoff)
            s.pressure = std::max(s.pressure, k.T * (s.damage - 1));
          return;
        }
      const Eigen::Matrix3d D = 0.5 * (L + L.transpose());
      const double rate       = std::sqrt(2.0 / 3.0 * D.cwiseProduct(D).sum());
      const double rf         = rate_factor(rate);

      // Elastic trial deviator (Jaumann) and pressure with the current dP.
      // The shear modulus acts on the engineering strain rate (rho0/rho) D,
      // so that uniaxial strain gives S_xx = -4/3 G mu/(1+mu), the relation
      // HEL = P(mu) + 4/3 G mu/(1+mu) that ties Table 1's HEL to PHEL. A plain
      // Jaumann update would give 4/3 G ln(1+mu) and yield at 5.09 GPa
      // instead of 5.46 GPa (doc/jh2.md).
      jaumann_trial_stress(s.S, L, k.G * k.rho0 / rho, dt);
      double       p      = eos_pressure(mu) + s.bulking_pressure;
      const double p_min  = -k.T * (1 - s.damage);
      const double D_old  = s.damage;
      bool         failed = false;
      if (k.tensile_cutoff && p <= p_min)
        {
          // Tensile failure: the point reaches its hydrostatic tensile
          // strength and fails (LS-DYNA's FS < 0 rule).
          p      = p_min;
          failed = true;
        }

      // Radial return against the current strength.
      const double s_eq  = std::sqrt(1.5 * s.S.cwiseProduct(s.S).sum());
      const double s_y   = strength(p, s.damage, rf);
      double       d_eps = 0;
      if (s_eq > s_y)
        {
          s.S *= (s_eq > 0 ? s_y / s_eq : 0.0);
          d_eps = (s_eq - s_y) / (3.0 * k.G);
          s.plastic_strain += d_eps;
        }

      // Damage.
      if (failed)
        {
          // Failed in tension (a crack) unless already fully damaged, where
          // p_min = 0 and any tension just meets the broken material.
          if (D_old < 1)
            s.tensile_damage = 1.0;
          s.damage = 1.0;
        }
      else if (d_eps > 0)
        {
          const double ef = fracture_strain(p);
          if (ef > 0 && k.damage_length > 0)
            s.damage_driver += d_eps / ef;
          else if (ef > 0)
            s.damage = std::min(1.0, s.damage + d_eps / ef);
          else if (k.tensile_cutoff)
            s.damage = 1.0;
        }
      // Nonlocal damage follows the average of the neighbours' drivers up
      // to this step (set by the discretisation): this step's own
      // increment enters with the next step's average.
      if (k.damage_length > 0)
        s.damage = std::max(s.damage, std::min(1.0, s.nonlocal_driver));

      // Bulking: the elastic energy released as the strength drops turns
      // (fraction beta) into a pressure increment (only in compression).
      if (s.damage > D_old && mu > 1e-12) // compression beyond round-off
        {
          const double U_old = std::pow(strength(p, D_old, rf), 2) / (6 * k.G);
          const double U_new
            = std::pow(strength(p, s.damage, rf), 2) / (6 * k.G);
          const double dU    = std::max(U_old - U_new, 0.0);
          s.bulking_pressure = bulking_pressure(mu, s.bulking_pressure, dU);
        }
      // The strength may have dropped with D: clip the deviator once more.
      const double s_y_new = strength(p, s.damage, rf);
      const double s_eq2   = std::sqrt(1.5 * s.S.cwiseProduct(s.S).sum());
      if (s_eq2 > s_y_new)
        s.S *= (s_eq2 > 0 ? s_y_new / s_eq2 : 0.0);

      s.pressure = eos_pressure(mu) + s.bulking_pressure;
      if (k.tensile_cutoff)
        s.pressure = std::max(s.pressure, k.T * (s.damage - 1));
    }



    double
    JH2::longitudinal_wave_speed(const PointState &, const double rho) const
    {
      const double mu = rho / k.rho0 - 1.0;
      return std::sqrt(std::max(eos_tangent(mu), k.K1) / rho
                       + 4.0 / 3.0 * k.G / rho);
    }



    double
    JH2::bulk_sound_speed(const PointState &, const double rho) const
    {
      const double mu = rho / k.rho0 - 1.0;
      return std::sqrt(std::max(eos_tangent(mu), 0.0) / rho);
    }



    void
    check_jh2_constants(const JH2Constants &k, std::ostream &log)
    {
      require_positive(k.rho0, "Material/Density");
      require_positive(k.G, "Material/JH-2/G");
      require_positive(k.K1, "Material/JH-2/K1");
      require_positive(k.HEL, "Material/JH-2/HEL");
      require_positive(k.PHEL, "Material/JH-2/PHEL");
      require_positive(k.T, "Material/JH-2/T");
      require_positive(k.D1, "Material/JH-2/D1");
      require_positive(k.eps0, "Material/JH-2/EPS0");
      require(k.HEL > k.PHEL,
              "Material/JH-2/HEL",
              format_number(k.HEL),
              "it must exceed PHEL (" + format_number(k.PHEL) + " Pa)");
      // EOS tangent K1 + 2 K2 mu + 3 K3 mu^2 must stay positive in
      // compression (0 < mu <= 1).
      const JH2 m(k);
      double    worst = 1e300, at = 0;
      for (int i = 1; i <= 10000; ++i)
        {
          const double mu = i * 1e-4;
          if (m.eos_tangent(mu) < worst)
            {
              worst = m.eos_tangent(mu);
              at    = mu;
            }
        }
      require(worst > 0,
              "Material/JH-2/K2",
              format_number(k.K2),
              "with K1 and K3 it makes the EOS tangent dP/dmu negative ("
                + format_number(worst) + " Pa at mu = " + format_number(at)
                + "): pressure would fall under compression");
      const double mu = m.mu_hel();
      const double p  = m.eos_pressure(mu);
      if (std::abs(p - k.PHEL) > 0.01 * k.PHEL)
        log << "crater: warning: JH-2 constants are not consistent: HEL = "
            << k.HEL << " Pa gives mu_HEL = " << mu << " and P(mu_HEL) = " << p
            << " Pa, but PHEL = " << k.PHEL << " Pa (differs by "
            << 100 * (p - k.PHEL) / k.PHEL << "%).\n";
    }
  } // namespace material
} // namespace crater
