#ifndef crater_material_material_h
#define crater_material_material_h

#include <Eigen/Core>

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>

namespace dealii
{
  class ParameterHandler;
}

namespace crater
{
  class Summary;

  namespace material
  {
    /**
     * Damage from which a point counts as fully damaged (failed) in every
     * figure: damaged volumes, crater removal, cracks.
     */
    constexpr double full_damage = 0.99;

    /**
     * The state of one material point. Tensors are 3x3 in every dimension:
     * plane strain embeds the in-plane velocity gradient with zero
     * out-of-plane rows, so one point update serves 2D and 3D.
     */
    struct PointState
    {
      Eigen::Matrix3d S = Eigen::Matrix3d::Zero(); //< deviatoric stress (Pa)
      double          pressure         = 0;        //< p = -tr(sigma)/3 (Pa)
      double          damage           = 0;        //< D in [0, 1]
      double          plastic_strain   = 0;        //< equivalent plastic strain
      double          bulking_pressure = 0;        //< JH-2 dP (Pa)
      /** Nonlocal damage (Material::damage_length() > 0): the point's own
       * sum of damage increments, and the average of that sum over the
       * damage length around it, which the discretisation sets before each
       * update and which the damage follows. */
      double damage_driver   = 0;
      double nonlocal_driver = 0; //< input
      // Tensile cracking (Material/Tensile failure; zero when unused).
      double tensile_damage     = 0; //< D_t in [0, 1]: cracks opened by tension
      double flaw_strain        = 0; //< activation strain of the weakest flaw
      double tensile_strain_max = 0; //< largest sigma_1 / E reached
      /** Largest sigma_1 / E reached since the point flowed beyond the
       * deformation flaws' threshold (0 before): the tension that loads the
       * deformation zone's flaws, which do not exist before the flow. */
      double flow_tension_max = 0;
      double fracture_energy  = 0; //< dissipated by cracking (J/m^3)
      /** The point's size (m): the crack band width, set by the
       * discretisation (SPH: the kernel support 2h); input only. */
      double length = 0;
      /** The free surface the point carries per unit of its volume (1/m; 0
       * inside the body; SPH: 1/dx in the surface layer), set by the
       * discretisation: a surface flaw law draws and counts its flaws on
       * it. Input only. */
      double surface_per_volume = 0;
    };

    /**
     * True for a point counted as failed in the figures (damaged volumes,
     * crater removal): fully damaged by the model's own damage or by
     * tensile cracks.
     */
    inline bool
    failed(const double damage, const double tensile_damage)
    {
      return damage >= full_damage || tensile_damage >= full_damage;
    }

    /** Linear-elastic moduli of a material at its reference state. */
    struct ElasticModuli
    {
      double bulk    = 0; //< K (Pa)
      double shear   = 0; //< G (Pa)
      double youngs  = 0; //< E = 9KG/(3K+G) (Pa)
      double poisson = 0; //< nu = (3K-2G)/(2(3K+G))
    };

    /**
     * A material law as a pure point update: (state, velocity gradient over
     * the step, density, dt) -> new state. It knows nothing of SPH, so it is
     * tested on its own and reused by any discretisation. One virtual call
     * per particle and step, never per pair.
     */
    class Material
    {
    public:
      virtual ~Material() = default;

      /**
       * Advance @p state over @p dt under the velocity gradient @p L
       * (L_ab = dv_a/dx_b, constant over the step) to the density @p rho.
       * The deviatoric stress is rotated with the Jaumann rate.
       */
      virtual void
      update(PointState            &state,
             const Eigen::Matrix3d &L,
             double                 rho,
             double                 dt) const = 0;

      /** Reference density rho0 (kg/m^3). */
      virtual double
      reference_density() const = 0;

      /** Longitudinal wave speed sqrt((K + 4G/3)/rho) for the CFL step (m/s).
       */
      virtual double
      longitudinal_wave_speed(const PointState &state, double rho) const = 0;

      /** Bulk sound speed sqrt(K/rho) for artificial viscosity (m/s). */
      virtual double
      bulk_sound_speed(const PointState &state, double rho) const = 0;

      virtual std::string
      name() const = 0;

      /**
       * The small-strain moduli of the intact material at rho0: what a
       * scene's theory (Hertz, wave speeds, plate bending) uses.
       */
      virtual ElasticModuli
      reference_moduli() const = 0;

      /**
       * True for a linear elastic law, the only one for which the
       * verification scenes' closed forms hold.
       */
      virtual bool
      is_linear_elastic() const
      {
        return false;
      }

      /**
       * The Hugoniot elastic limit (Pa) and the compression mu = rho/rho0 -
       * 1 at which uniaxial strain reaches it; {0, 0} for a law without one.
       */
      virtual std::pair<double, double>
      hugoniot_elastic_limit() const
      {
        return {0.0, 0.0};
      }

      /**
       * The radius (m) over which the damage of plastic flow is averaged
       * (doc/jh2.md, nonlocal damage): the discretisation then sets
       * PointState::nonlocal_driver from the neighbours' damage_driver
       * before every update. 0 (default): local damage.
       */
      virtual double
      damage_length() const
      {
        return 0;
      }

      /**
       * Set the history a point starts with (a tensile failure model draws
       * its flaws here). @p volume is the point's volume (m^3), @p key a
       * stable number of the point, PointState::surface_per_volume its
       * share of the free surface: the draw depends on them and the seed only,
       * never on thread or rank. Default: nothing.
       */
      virtual void
      initialise_point(PointState & /*state*/,
                       double /*volume*/,
                       std::uint64_t /*key*/) const
      {}

      /**
       * The Weibull risk of a point's history: the expected number of flaws
       * in its @p volume (m^3), and on its free surface (PointState::
       * surface_per_volume times the volume), that
       * the largest tension it saw would have opened. Summed over a body it
       * does not depend on the spacing.
       * Default (no flaws): 0.
       */
      virtual double
      expected_flaws(const PointState & /*state*/, double /*volume*/) const
      {
        return 0;
      }

      /**
       * The model's derived constants for summary.json, for points of
       * @p volume (m^3) and size (crack band width) @p length (m). Default:
       * none.
       */
      virtual void
      describe(Summary & /*summary*/,
               double /*volume*/,
               double /*length*/) const
      {}
    };

    /** The Material subsection: model choice and all models' entries. */
    void
    declare_parameters(dealii::ParameterHandler &prm);

    /**
     * Build the selected model from the Material subsection; warnings about
     * the constants (JH-2's HEL consistency) go to @p log.
     */
    std::unique_ptr<Material>
    create(dealii::ParameterHandler &prm, std::ostream &log);

    struct JH2Constants;
    /** The JH-2 constants from Material and Material/JH-2. */
    JH2Constants
    parse_jh2(dealii::ParameterHandler &prm);
  } // namespace material
} // namespace crater

#endif
