// The flaw model (material::FlawDamage around a linear elastic glass, E 74.56
// GPa, nu 0.2263, K_c 0.82 MPa m^1/2, m = 6), point by point:
// - G_c = K_c^2 (1 - nu^2) / E = 8.556 J/m^2 (closed form);
// - uniaxial stress at a slow rate: the point holds sigma_f = E eps_min (its
//   drawn flaw) to 0.1%, softens linearly, and once open has dissipated
//   G_c / w per volume (the crack band; exact for the triangle), to 0.5%;
// - the rate dependence against its closed form: in the growth-limited
//   regime (D below the band's damage) D^(1/3) = c_g / R_s int_ta^t
//   (sigma_1 / sigma_f)^(m/3) dt' with sigma_1(t) the intact stress of the
//   same path, and the peak of (1 - D) sigma_1 within 1% at three rates;
//   at 1e11 and 1e12/s, where the peak is far above sigma_f, the peak
//   against the Grady-Kipp limit sigma* = sigma_f beta t* (m+3)/(m+4)
//   (derived below) within 5% and its log-slope against 3/(m + 3) within 5%;
// - weakest link: bars of n points under one stress fail at their weakest
//   point; the mean strength of bars of volumes V and 8V follows
//   8^(-1/m) within 2%, and a bar of the same volume made of 8x smaller
//   points has the same mean strength within 2% (the draw does not depend
//   on the spacing). 4000 bars each.
// - the seed: the same (seed, key) gives the same flaw, another seed another;
// - comminuted glass (the wrapped law's compressive damage D, here set on
//   the state): its tensile pressure kept by default, scaled by 1 - D
//   (to round-off) with Comminuted glass carries tension = false.

#include <crater/material/elastic.h>
#include <crater/material/flaws.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "../tests.h"

using namespace crater_tests;
using crater::material::Elastic;
using crater::material::FlawDamage;
using crater::material::FlawParameters;
using crater::material::PointState;

namespace
{
  const double E = 74.56e9, nu = 0.2263, rho0 = 2530;

  std::unique_ptr<FlawDamage>
  make_model(const unsigned int seed = 1)
  {
    FlawParameters k;
    k.weibull_m = 6;
    k.strength  = 0.5e9;
    k.volume    = 1e-18;
    k.seed      = seed;
    return std::make_unique<FlawDamage>(std::make_unique<Elastic>(rho0, E, nu),
                                        k);
  }

  /**
   * Drive uniaxial stress at @p rate (L = rate diag(1, -nu, -nu)) in
   * @p steps of @p dt; call @p record(t, state) after each step.
   */
  void
  uniaxial_stress(const crater::material::Material                      &m,
                  PointState                                            &s,
                  const double                                           rate,
                  const double                                           dt,
                  const unsigned int                                     steps,
                  const std::function<void(double, const PointState &)> &record)
  {
    Eigen::Matrix3d L = Eigen::Matrix3d::Zero();
    L(0, 0)           = rate;
    L(1, 1) = L(2, 2) = -nu * rate;
    double J          = 1; // det F
    for (unsigned int n = 1; n <= steps; ++n)
      {
        J *= std::exp(dt * L.trace());
        m.update(s, L, rho0 / J, dt);
        record(n * dt, s);
      }
  }

  double
  axial(const PointState &s)
  {
    return s.S(0, 0) - s.pressure;
  }
} // namespace

int
main()
{
  const auto   model = make_model();
  const double Gc    = 0.82e6 * 0.82e6 * (1 - nu * nu) / E;
  check_relative("G_c = K_c^2 (1 - nu^2) / E",
                 model->fracture_energy(),
                 Gc,
                 1e-12);

  // A point of 0.1 um: w = V^(1/3).
  const double V = 1e-21, w = std::cbrt(V);
  PointState   s0;
  s0.length = w;
  model->initialise_point(s0, V, 7);
  const double sigma_f = E * s0.flaw_strain;
  out() << "flaw strength of the point: " << num(sigma_f) << " Pa" << std::endl;

  // Slow: strength, softening, energy.
  {
    PointState         s    = s0;
    const double       rate = 1e3, eps_end = 3 * 2 * Gc / (sigma_f * w);
    const unsigned int steps = 200000;
    double             peak  = 0;
    uniaxial_stress(*model,
                    s,
                    rate,
                    eps_end / rate / steps,
                    steps,
                    [&](double, const PointState &p) {
                      peak = std::max(peak, axial(p));
                    });
    check_relative("slow uniaxial stress: peak = sigma_f", peak, sigma_f, 1e-3);
    check("slow uniaxial stress: the crack opened (D_t = 1)",
          s.tensile_damage == 1.0,
          num(s.tensile_damage));
    check_relative("dissipated energy x w = G_c",
                   s.fracture_energy * w,
                   Gc,
                   5e-3);
  }

  // Fast: the closed form of the growth-limited damage. sigma_1(t) of the
  // intact path from an elastic point on the same path.
  const Elastic intact(rho0, E, nu);
  const double  Rs = std::cbrt(3 / (4 * M_PI)) * w, cg = model->crack_speed();
  const double  m = 6;
  std::vector<double> peaks, rates = {1e8, 1e9, 1e10};
  for (const double rate : rates)
    {
      const unsigned int  steps = 400000;
      const double        t_end = 3 * sigma_f / E / rate;
      const double        dt    = t_end / steps;
      std::vector<double> sig1;
      PointState          e;
      uniaxial_stress(
        intact, e, rate, dt, steps, [&](double, const PointState &p) {
          sig1.push_back(axial(p));
        });
      double     peak = 0, D_at_peak = 0, kappa_at_peak = 0;
      PointState s = s0;
      uniaxial_stress(
        *model, s, rate, dt, steps, [&](double, const PointState &p) {
          if (axial(p) > peak)
            {
              peak          = axial(p);
              D_at_peak     = p.tensile_damage;
              kappa_at_peak = p.tensile_strain_max;
            }
        });
      // Closed form: integrate (sigma_1/sigma_f)^(m/3) from activation
      // (trapezoid on the recorded intact stress).
      double integral = 0, cf_peak = 0;
      for (unsigned int n = 1; n < sig1.size(); ++n)
        {
          const double a = sig1[n - 1] / sigma_f, b = sig1[n] / sigma_f;
          if (b > 1)
            integral
              += 0.5 * dt
                 * (std::pow(std::max(a, 1.0), m / 3) + std::pow(b, m / 3));
          const double D = std::min(1.0, std::pow(cg / Rs * integral, 3));
          cf_peak        = std::max(cf_peak, (1 - D) * sig1[n]);
        }
      const double Dband = model->band_damage(kappa_at_peak, s0.flaw_strain, w);
      check("rate " + num(rate) + "/s: growth-limited at the peak (D < band D)",
            D_at_peak < Dband,
            num(D_at_peak) + " < " + num(Dband));
      check_relative("rate " + num(rate) + "/s: peak against the closed form",
                     peak,
                     cf_peak,
                     1e-2);
      out() << "  peak / sigma_f = " << std::fixed << std::setprecision(3)
            << peak / sigma_f << std::endl;
      peaks.push_back(peak);
    }
  // Far above: the Grady-Kipp limit. With sigma_1 = E rate t and no
  // activation offset, D = alpha t^(m+3), alpha = (c_g/R_s)^3 beta^m
  // (3/(m+3))^3, beta = E rate / sigma_f; the peak is at D = 1/(m+4):
  // sigma* = sigma_f beta t* (m+3)/(m+4), t* = ((m+4) alpha)^(-1/(m+3)),
  // which grows as rate^(3/(m+3)).
  for (const double rate : {1e11, 1e12})
    {
      const double beta = E * rate / sigma_f;
      const double alpha
        = std::pow(cg / Rs, 3) * std::pow(beta, m) * std::pow(3 / (m + 3), 3);
      const double       t_star = std::pow((m + 4) * alpha, -1 / (m + 3));
      const double       gk     = sigma_f * beta * t_star * (m + 3) / (m + 4);
      const unsigned int steps  = 400000;
      const double       dt     = 2 * t_star / steps;
      double             peak   = 0;
      PointState         s      = s0;
      uniaxial_stress(
        *model, s, rate, dt, steps, [&](double, const PointState &p) {
          peak = std::max(peak, axial(p));
        });
      check_relative("rate " + num(rate)
                       + "/s: peak against the Grady-Kipp limit",
                     peak,
                     gk,
                     0.05);
      out() << "  peak / sigma_f = " << std::fixed << std::setprecision(3)
            << peak / sigma_f << std::endl;
      peaks.push_back(peak);
    }
  const double slope = std::log(peaks[4] / peaks[3]) / std::log(10.0);
  check_relative("log-slope of the strength at 1e11-1e12/s against 3/(m+3)",
                 slope,
                 3 / (m + 3),
                 0.05);

  // Weakest link: bars of n points of volume v fail at their weakest point.
  const auto bar_mean = [&](const unsigned int n, const double v) {
    const unsigned int bars = 4000;
    double             sum  = 0;
    std::uint64_t      key  = 0;
    for (unsigned int b = 0; b < bars; ++b)
      {
        double weakest = 1e300;
        for (unsigned int i = 0; i < n; ++i)
          {
            PointState p;
            model->initialise_point(p, v, key++);
            weakest = std::min(weakest, E * p.flaw_strain);
          }
        sum += weakest;
      }
    return sum / bars;
  };
  const double s1 = bar_mean(8, V), s8 = bar_mean(64, V),
               s8fine = bar_mean(512, V / 8);
  check_relative("mean strength of bars of volume 8V over V = 8^(-1/m)",
                 s8 / s1,
                 std::pow(8.0, -1 / m),
                 2e-2);
  check_relative("same bar volume in 8x smaller points: same mean strength",
                 s8fine,
                 s8,
                 2e-2);

  // Seeds.
  {
    PointState a, b, c;
    make_model(3)->initialise_point(a, V, 11);
    make_model(3)->initialise_point(b, V, 11);
    make_model(4)->initialise_point(c, V, 11);
    check("same seed and key: same flaw; another seed: another",
          a.flaw_strain == b.flaw_strain && a.flaw_strain != c.flaw_strain);
  }

  // Comminuted glass: under a hydrostatic expansion below the flaw strength
  // a point whose wrapped law reports compressive damage D carries the
  // law's tension (the default) or (1 - D) of it.
  for (const double D : {0.5, 1.0})
    {
      FlawParameters k;
      k.strength = 1e12; // no flaw opens
      k.volume   = 1e-18;
      const Elastic intact(rho0, E, nu);
      PointState    law, kept, scaled;
      law.damage = kept.damage = scaled.damage = D;
      kept.length = scaled.length = w;
      const Eigen::Matrix3d L     = 1e6 * Eigen::Matrix3d::Identity();
      const double          dt = 1e-9, rho = rho0 * std::exp(-3e-3);
      intact.update(law, L, rho, dt);
      FlawDamage(std::make_unique<Elastic>(rho0, E, nu), k)
        .update(kept, L, rho, dt);
      k.comminuted_tension = false;
      FlawDamage(std::make_unique<Elastic>(rho0, E, nu), k)
        .update(scaled, L, rho, dt);
      check("D = " + num(D)
              + ": tension kept by default, (1 - D) of it "
                "with Comminuted glass carries tension = false",
            law.pressure < 0 && kept.pressure == law.pressure
              && std::abs(scaled.pressure - (1 - D) * law.pressure)
                   <= 1e-12 * std::abs(law.pressure),
            num(law.pressure) + " / " + num(kept.pressure) + " / "
              + num(scaled.pressure) + " Pa");
    }
  return finish();
}
