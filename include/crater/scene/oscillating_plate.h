#ifndef crater_scene_oscillating_plate_h
#define crater_scene_oscillating_plate_h

#include <crater/analysis/oscillation.h>
#include <crater/scene/scene.h>

#include <string>

namespace crater
{
  namespace scene
  {
    /** The entries of the Oscillating plate subsection (SI units). */
    struct OscillatingPlateParameters
    {
      double       length = 0.2, thickness = 0.02, clamp = 0.05; //< m
      double       vf          = 0.01;
      unsigned int wall_layers = 3;
      std::string  lattice     = "cell centred";

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Length",
              length,
              Double(0),
              "Free length L of the plate beyond the clamp (m).");
        entry("Thickness", thickness, Double(0), "Thickness H (m).");
        entry("Clamp length",
              clamp,
              Double(0),
              "Length of the plate inside the clamp, x < 0 (m).");
        entry("Wall layers",
              wall_layers,
              Integer(1, 10),
              "Fixed particle layers around the clamped part.");
        entry("Velocity factor",
              vf,
              Double(0, 1),
              "Vf: the tip starts at about 2 Vf c0 (dimensionless). Keep Vf <= "
              "0.01 for the linear frequency.");
        entry("Lattice",
              lattice,
              Selection("cell centred|PySPH"),
              "cell centred: H/dx rows, the plate is exactly H thick. PySPH: "
              "rows on both faces (H/dx + 1), as PySPH's example, for "
              "benchmarks.");
      }
    };

    /**
     * Gray, Monaghan & Swift's clamped plate (plane strain): a plate of length
     * L beyond the clamp and thickness H, whose part x < 0 (length L/4) sits
     * between fixed wall layers; initial velocity of the first bending mode,
     * v_y = Vf c0 [M (cos kx - cosh kx) - N (sin kx - sinh kx)] / Q, kL =
     * 1.875. Thin-plate theory: omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)).
     *
     * Lattice "cell centred" puts H/dx rows at cell centres, so the plate is
     * exactly H thick; "PySPH" copies PySPH's example (rows on both faces,
     * H/dx + 1 rows) for like-for-like benchmarks.
     */
    template <int dim>
    class OscillatingPlate : public Scene<dim>,
                             private OscillatingPlateParameters
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      explicit OscillatingPlate(dealii::ParameterHandler &prm);

      void
      build(const sph::SolverParameters &sph,
            const material::Material    &material,
            sph::ParticleStorage<dim>   &particles,
            std::vector<sph::Plane>     &symmetry_planes) override;
      double
      default_end_time(const material::Material &material) const override;
      void
      observe(double time, const sph::ParticleStorage<dim> &p) override;
      void
      add_series(TimeSeries                      &row,
                 const sph::ParticleStorage<dim> &p) const override;
      void
      finish(const sph::ParticleStorage<dim> &p,
             const material::Material        &material,
             Summary                         &summary) override;

      double
      theory_period(const material::Material &material) const;

    private:
      bool                      pysph_layout = false;
      std::vector<unsigned int> tip;
      double                    tip_y0 = 0;
      analysis::ZeroCrossings   crossings; //< of the tip through y0
      double                    max_deflection = 0;
      double
      tip_deflection(const sph::ParticleStorage<dim> &p) const;
    };
  } // namespace scene
} // namespace crater

#endif
