#ifndef crater_scene_block_h
#define crater_scene_block_h

#include <crater/scene/scene.h>

namespace crater
{
  namespace scene
  {
    /**
     * A rectangular block on a cell-centred lattice, with symmetry planes,
     * fixed particle layers or absorbing dashpots on any axis-aligned face, an
     * initial rigid motion and an optional random velocity. The base of the
     * verification blocks (free block, momentum conservation, benchmark) and of
     * the glass target.
     */
    template <int dim>
    class Block : public Scene<dim>
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      explicit Block(dealii::ParameterHandler &prm);

      void
      build(const sph::SolverParameters &sph,
            const material::Material    &material,
            sph::ParticleStorage<dim>   &particles,
            std::vector<sph::Plane>     &symmetry_planes) override;
      double
      default_end_time(const material::Material &material) const override;

    protected:
      std::vector<double>      size, origin, velocity, angular_velocity;
      double                   random_amplitude = 0;
      unsigned int             fixed_layers     = 3;
      std::vector<std::string> symmetry_text, fixed_faces, absorbing_faces;
    };
  } // namespace scene
} // namespace crater

#endif
