#ifndef crater_material_jh2_h
#define crater_material_jh2_h

#include <crater/material/material.h>

#include <iosfwd>

namespace crater
{
  namespace material
  {
    /** The constants of the Johnson-Holmquist-2 model (SI units). */
    struct JH2Constants
    {
      double rho0  = 2530;   //< kg/m^3
      double G     = 30.4e9; //< shear modulus (Pa)
      double A     = 0.93;   //< intact strength coefficient
      double N     = 0.77;   //< intact strength exponent
      double B     = 0.088;  //< fractured strength coefficient
      double M     = 0.35;   //< fractured strength exponent
      double C     = 0.003;  //< strain-rate coefficient
      double eps0  = 1.0;    //< reference strain rate (1/s)
      double T     = 0.15e9; //< tensile strength (Pa)
      double SFMAX = 0.5;    //< cap of the normalised fractured strength
      double HEL   = 5.95e9; //< Hugoniot elastic limit (Pa)
      double PHEL  = 2.92e9; //< pressure at the HEL (Pa)
      double D1    = 0.053;  //< fracture strain coefficient
      double D2    = 0.85;   //< fracture strain exponent
      double K1    = 45.4e9; //< EOS (Pa)
      double K2    = -138e9; //< EOS (Pa)
      double K3    = 290e9;  //< EOS (Pa)
      double beta  = 1.0;    //< bulking fraction
      double min_fracture_strain = 0.0; //< floor of eps_f
      /** Radius (m) of the nonlocal average of the damage of plastic flow;
       * 0: local (Table 1's model). */
      double damage_length = 0.0;
      /**
       * JH-2's own tensile failure: the pressure is floored at -T (1 - D)
       * and a point reaching it fails. False under a tensile failure model
       * (FlawDamage), which then opens the cracks: no floor, and no damage
       * from plastic flow where eps_f = 0 (p <= -T).
       */
      bool tensile_cutoff = true;
    };

    /**
     * Johnson-Holmquist-2 ceramic/glass model (paper Eqs. 9-14) as a point
     * update. Choices (doc/jh2.md): the bulking pressure dP is kept in
     * tension (as OpenRadioss LAW79); the pressure is floored at -T (1 - D)
     * and a point that reaches that floor fails (D = 1, LS-DYNA's FS < 0
     * rule); one-step radial return with the textbook plastic strain
     * (sigma_trial - sigma_y) / (3G); strain rate sqrt(2/3 D:D) (LS-DYNA),
     * its factor only above eps0.
     */
    class JH2 : public Material
    {
    public:
      explicit JH2(const JH2Constants &constants);

      void
      update(PointState            &state,
             const Eigen::Matrix3d &L,
             double                 rho,
             double                 dt) const override;

      double
      reference_density() const override
      {
        return k.rho0;
      }
      double
      longitudinal_wave_speed(const PointState &state,
                              double            rho) const override;
      double
      bulk_sound_speed(const PointState &state, double rho) const override;
      std::string
      name() const override
      {
        return "JH-2";
      }

      double
      damage_length() const override
      {
        return k.damage_length;
      }

      /** K1 and G; E and nu follow from them. */
      ElasticModuli
      reference_moduli() const override;
      std::pair<double, double>
      hugoniot_elastic_limit() const override
      {
        return {k.HEL, mu_hel()};
      }

      const JH2Constants &
      constants() const
      {
        return k;
      }
      /** sigma_HEL = 1.5 (HEL - PHEL) (Pa). */
      double
      sigma_hel() const
      {
        return s_hel;
      }
      /** EOS without bulking: K1 mu + K2 mu^2 + K3 mu^3 (mu > 0), K1 mu. */
      double
      eos_pressure(double mu) const;
      /** dP/dmu of the EOS. */
      double
      eos_tangent(double mu) const;
      /** Intact and fractured strengths (Pa) at pressure p, rate factor 1. */
      double
      intact_strength(double p, double rate_factor = 1.0) const;
      double
      fractured_strength(double p, double rate_factor = 1.0) const;
      /** Strength sigma_i - D (sigma_i - sigma_f) (Pa). */
      double
      strength(double p, double damage, double rate_factor = 1.0) const;
      /** Fracture strain D1 (P* + T*)^D2 (with the floor). */
      double
      fracture_strain(double p) const;
      /** 1 + C ln(rate/eps0) above eps0, else 1. */
      double
      rate_factor(double strain_rate) const;
      /** mu solving HEL = P(mu) + 4/3 G mu/(1+mu). */
      double
      mu_hel() const;
      /** New bulking pressure after releasing @p dU (Pa) at @p mu. */
      double
      bulking_pressure(double mu, double dP_old, double dU) const;

    private:
      JH2Constants k;
      double       s_hel;
    };

    /**
     * Check a constant set: refuse impossible values (InputError naming the
     * entry) and write a warning to @p log when P(mu_HEL) differs from PHEL
     * by more than 1%.
     */
    void
    check_jh2_constants(const JH2Constants &k, std::ostream &log);
  } // namespace material
} // namespace crater

#endif
