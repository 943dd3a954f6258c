#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/base/summary.h>
#include <crater/material/flaws.h>

#include <deal.II/base/parameter_handler.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crater
{
  namespace material
  {
    template <class Entry>
    void
    FlawParameters::entries(Entry &&entry)
    {
      using namespace dealii::Patterns;
      entry("Fracture toughness",
            toughness,
            Double(0),
            "Mode I fracture toughness K_c (Pa m^1/2). The energy per crack "
            "area is G_c = K_c^2 (1 - nu^2) / E with the intact moduli. "
            "Default: K9 by Vickers indentation, 0.82 MPa m^1/2 "
            "(doc/fracture.md).");
      entry("Weibull modulus",
            weibull_m,
            Double(1, 1000),
            "Weibull modulus m of the flaw strengths (dimensionless): a "
            "volume V survives the tensile stress sigma with probability "
            "exp(-(V/V_w) (sigma/sigma_w)^m).");
      entry("Reference strength",
            strength,
            Double(0),
            "Weibull scale sigma_w (Pa): the characteristic tensile strength "
            "of the reference volume V_w.");
      entry("Reference volume",
            volume,
            Double(0),
            "The volume V_w (m^3) at which the characteristic strength is "
            "sigma_w.");
      entry("Crack speed",
            crack_speed,
            Double(0, 1),
            "Crack growth speed c_g as a fraction of the longitudinal wave "
            "speed (dimensionless; 0.4 as Benz & Asphaug).");
      entry("Surface Weibull modulus",
            surface_m,
            Double(1, 1000),
            "Weibull modulus m_s of the surface flaws (dimensionless): a free "
            "surface of area A survives the tension sigma with probability "
            "exp(-(A/A_s) (sigma/sigma_s)^m_s), on top of the volume flaws.");
      entry("Surface reference strength",
            surface_strength,
            Double(0),
            "Scale sigma_s of the surface flaws (Pa): the characteristic "
            "strength of the area A_s. 0: no surface flaws (the default: only "
            "volume flaws). The glass's free surface is the impact face.");
      entry("Surface reference area",
            surface_area,
            Double(0),
            "The area A_s (m^2) at which the surface flaws' characteristic "
            "strength is sigma_s. ASTM E1300's k (m^12 N^-7) is 1 / (A_s "
            "sigma_s^m_s).");
      entry("Deformation flaw strength",
            plastic_strength,
            Double(0),
            "Tension (Pa) at which a point that has flowed plastically (a "
            "plastic strain above 0.1%) opens at the latest: the flaws the "
            "deformation zone makes itself (shear faults), which Lawn & Evans "
            "1977 extend at theta H, theta about 0.2, the tension at the "
            "zone's boundary; whether the opening grows is the crack band's "
            "G_c. 0: none (the default; the paper glass's JH-2 damages "
            "instead).");
      entry("Random seed",
            seed,
            Integer(0),
            "Seed of the flaw draw: the same seed gives the same flaws at any "
            "thread count.");
      entry("Comminuted glass carries tension",
            comminuted_tension,
            Bool(),
            "true: the wrapped law's tensile pressure is kept wherever its "
            "compressive damage D stands (the results recorded in doc/"
            "validation.md). false: it is scaled by 1 - D, as JH-2's own "
            "limit -T (1 - D), so fully comminuted glass carries no "
            "tension and only intact glass loads the flaws; recommended "
            "for crack studies (doc/fracture.md).");
    }



    void
    declare_flaw_parameters(dealii::ParameterHandler &prm,
                            const FlawParameters     &defaults)
    {
      declare_entries(prm, "Flaws", defaults);
    }



    FlawParameters
    parse_flaw_parameters(dealii::ParameterHandler &prm,
                          const std::string        &path)
    {
      FlawParameters k;
      read_entries(prm, "Flaws", k);
      require_positive(k.toughness, path + "/Fracture toughness");
      require_positive(k.strength, path + "/Reference strength");
      require_positive(k.volume, path + "/Reference volume");
      require_positive(k.crack_speed, path + "/Crack speed");
      require_positive(k.surface_area, path + "/Surface reference area");
      return k;
    }



    FlawDamage::FlawDamage(std::unique_ptr<Material> intact_model,
                           const FlawParameters     &constants)
      : intact(std::move(intact_model))
      , k(constants)
      , moduli(intact->reference_moduli())
    {
      const double E_plane
        = moduli.youngs / (1 - moduli.poisson * moduli.poisson);
      Gc = k.toughness * k.toughness / E_plane;
      cg = k.crack_speed
           * std::sqrt((moduli.bulk + 4.0 / 3.0 * moduli.shear)
                       / intact->reference_density());
    }



    double
    FlawDamage::hazard(const double sigma,
                       const double volume,
                       const double area) const
    {
      double H = volume / k.volume * std::pow(sigma / k.strength, k.weibull_m);
      if (area > 0 && k.surface_strength > 0)
        H += area / k.surface_area
             * std::pow(sigma / k.surface_strength, k.surface_m);
      return H;
    }



    double
    FlawDamage::flaw_strain(const double volume,
                            const double u,
                            const double area) const
    {
      const double c = -std::log(u);
      // Volume flaws alone: the closed form.
      if (!(area > 0 && k.surface_strength > 0))
        return k.strength / moduli.youngs
               * std::pow(c * k.volume / volume, 1.0 / k.weibull_m);
      const double sv
        = k.strength * std::pow(c * k.volume / volume, 1.0 / k.weibull_m);
      // Both: H is increasing; each law alone reaches c at or above the
      // root, and at 2^(-1/m_min) times the lower of the two each term is
      // at most c/2. Bisection in log(sigma) to round-off.
      const double ss
        = k.surface_strength
          * std::pow(c * k.surface_area / area, 1.0 / k.surface_m);
      double hi = std::log(std::min(sv, ss));
      double lo
        = hi - std::log(2.0) / std::min(k.weibull_m, k.surface_m) - 1e-12;
      for (int it = 0; it < 200 && hi - lo > 1e-15 * std::abs(hi); ++it)
        {
          const double mid                                    = 0.5 * (lo + hi);
          (hazard(std::exp(mid), volume, area) > c ? hi : lo) = mid;
        }
      return std::exp(0.5 * (lo + hi)) / moduli.youngs;
    }



    double
    FlawDamage::snapback_strength(const double w) const
    {
      return std::sqrt(2.0 * moduli.youngs * Gc / w);
    }



    double
    FlawDamage::band_damage(const double kappa,
                            const double eps_f,
                            const double w) const
    {
      const double eps_u = 2.0 * Gc / (moduli.youngs * eps_f * w);
      if (eps_u <= eps_f || kappa >= eps_u)
        return 1.0;
      if (kappa <= eps_f)
        return 0.0;
      return 1.0 - (eps_f / kappa) * (eps_u - kappa) / (eps_u - eps_f);
    }



    void
    FlawDamage::initialise_point(PointState         &s,
                                 const double        volume,
                                 const std::uint64_t key) const
    {
      intact->initialise_point(s, volume, key);
      // splitmix64 of (seed, key): one uniform number in (0, 1) per point.
      std::uint64_t z = key + 0x9e3779b97f4a7c15ULL * (k.seed + 1ULL);
      z               = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z               = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      z               = z ^ (z >> 31);
      const double u
        = (static_cast<double>(z >> 11) + 0.5) / 9007199254740992.0;
      s.flaw_strain = flaw_strain(volume, u, s.surface_per_volume * volume);
    }



    void
    FlawDamage::update(PointState            &s,
                       const Eigen::Matrix3d &L,
                       const double           rho,
                       const double           dt) const
    {
      // The intact material advances its own stress; S holds (1 - D_t)
      // times it.
      const double D0       = s.tensile_damage;
      PointState   intact_s = s;
      intact_s.S
        = D0 < 1 ? Eigen::Matrix3d(s.S / (1 - D0)) : Eigen::Matrix3d::Zero();
      intact->update(intact_s, L, rho, dt);
      const Eigen::Matrix3d &S = intact_s.S;
      // Comminuted glass (the law's compressive damage) cannot hold
      // tension: JH-2's own limit is -T (1 - D).
      const double p = intact_s.pressure < 0 && !k.comminuted_tension ?
                         (1 - intact_s.damage) * intact_s.pressure :
                         intact_s.pressure;

      double D = D0;
      if (dt > 0 && D0 < 1 && s.flaw_strain > 0)
        {
          // A point that has flowed carries the deformation zone's flaws,
          // loaded by the tension since the flow (they do not exist
          // before it); the drawn flaws by the whole history.
          const bool flowed = k.plastic_strength > 0
                              && intact_s.plastic_strain > plastic_flaw_strain;
          // sigma_1 <= -p + sqrt(2/3) |S|: the eigenvalues only when the
          // bound could raise a history.
          const double bound = -p + std::sqrt(2.0 / 3.0) * S.norm();
          const double lowest
            = flowed ? std::min(s.tensile_strain_max, s.flow_tension_max) :
                       s.tensile_strain_max;
          if (bound > lowest * moduli.youngs)
            {
              Eigen::Matrix3d sigma = S;
              sigma.diagonal().array() -= p;
              Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
              eig.computeDirect(sigma, Eigen::EigenvaluesOnly);
              const double e1      = eig.eigenvalues()[2] / moduli.youngs;
              s.tensile_strain_max = std::max(s.tensile_strain_max, e1);
              if (flowed)
                s.flow_tension_max = std::max(s.flow_tension_max, e1);
            }
          // The damage one population's open flaws give: growth-limited
          // (n^(1/3) c_g / R_s) and capped by the crack band.
          const auto opened
            = [&](const double kappa, const double ef, const double n3) {
                if (!(s.length > 0))
                  throw std::logic_error("FlawDamage: a point without a size "
                                         "(PointState::length) cannot crack");
                const double Rs = 0.6203504908994001 * s.length; // (3/4pi)^1/3
                const double r  = std::cbrt(D0) + dt * n3 * cg / Rs;
                return std::max(D0,
                                std::min(band_damage(kappa, ef, s.length),
                                         std::min(1.0, r * r * r)));
              };
          const double kappa = s.tensile_strain_max, ef = s.flaw_strain;
          if (kappa > ef)
            {
              // n^(1/3) of the n = H(E kappa) / H(E eps_min) active flaws
              // ((kappa / eps_min)^m with volume flaws alone).
              // Per unit volume: the ratio needs only the area per volume.
              const double a = s.surface_per_volume;
              const double n3
                = a > 0 && k.surface_strength > 0 ?
                    std::cbrt(hazard(moduli.youngs * kappa, 1, a)
                              / hazard(moduli.youngs * ef, 1, a)) :
                    std::pow(kappa / ef, k.weibull_m / 3.0);
              D = opened(kappa, ef, n3);
            }
          const double ef_flow = k.plastic_strength / moduli.youngs;
          if (flowed && s.flow_tension_max > ef_flow)
            D = std::max(D,
                         opened(s.flow_tension_max,
                                ef_flow,
                                std::pow(s.flow_tension_max / ef_flow,
                                         k.weibull_m / 3.0)));
          if (D > D0)
            {
              const double psi = S.squaredNorm() / (4 * moduli.shear)
                                 + (p < 0 ? p * p / (2 * moduli.bulk) : 0.0);
              s.fracture_energy += (D - D0) * psi;
            }
        }
      s.damage           = intact_s.damage;
      s.plastic_strain   = intact_s.plastic_strain;
      s.bulking_pressure = intact_s.bulking_pressure;
      s.damage_driver    = intact_s.damage_driver;
      s.tensile_damage   = D;
      s.S                = (1 - D) * S;
      s.pressure         = p < 0 ? (1 - D) * p : p;
    }



    double
    FlawDamage::expected_flaws(const PointState &s, const double V) const
    {
      return hazard(moduli.youngs * s.tensile_strain_max,
                    V,
                    s.surface_per_volume * V);
    }



    void
    FlawDamage::describe(Summary     &summary,
                         const double V,
                         const double length) const
    {
      intact->describe(summary, V, length);
      const double E      = moduli.youngs;
      const double median = E * flaw_strain(V, 0.5);
      const double s_sb   = snapback_strength(length);
      summary.set("flaw_fracture_energy_J_per_m2", Gc);
      summary.set("flaw_crack_speed_m_per_s", cg);
      summary.set("flaw_median_point_strength_Pa", median);
      summary.set("flaw_characteristic_length_m", E * Gc / (median * median));
      summary.set("flaw_crack_band_width_m", length);
      summary.set("flaw_snapback_strength_Pa", s_sb);
      summary.set("flaw_snapback_fraction",
                  std::exp(-(V / k.volume)
                           * std::pow(s_sb / k.strength, k.weibull_m)));
    }

    template void
    FlawParameters::entries<EntryDeclarer>(EntryDeclarer &&);
    template void
    FlawParameters::entries<EntryReader>(EntryReader &&);
  } // namespace material
} // namespace crater
