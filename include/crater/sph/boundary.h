#ifndef crater_sph_boundary_h
#define crater_sph_boundary_h

#include <crater/sph/particles.h>

#include <string>
#include <vector>

namespace crater
{
  namespace sph
  {
    /** An axis-aligned plane x[axis] = position. */
    struct Plane
    {
      int    axis     = 0;
      double position = 0;
    };

    /**
     * Symmetry planes by mirror ghosts: every particle within the list radius
     * of a plane is reflected across it; the ghost carries the mirrored
     * velocity (normal component reversed) and the mirrored tensors
     * T' = P T P, P = I - 2 n n. Planes are applied one after the other and
     * later planes also mirror earlier ghosts, which fills the corner where
     * two planes meet (quarter symmetry).
     */
    template <int dim>
    class SymmetryPlanes
    {
    public:
      SymmetryPlanes() = default;
      explicit SymmetryPlanes(const std::vector<Plane> &planes)
        : planes(planes)
      {}

      const std::vector<Plane> &
      get_planes() const
      {
        return planes;
      }

      bool
      empty() const
      {
        return planes.empty();
      }

      /** Append mirrors of everything in @p particles so far (owned and
       * halo; call after ParticleStorage::clear_ghosts()). */
      void
      make_ghosts(ParticleStorage<dim> &particles, double radius) const;

      /** Copy positions and velocities from parents into mirrors (halo
       * copies first: Domain). */
      static void
      update_kinematics(ParticleStorage<dim> &particles);

      /** Copy density, pressure, stress and the pair-loop tensors. */
      static void
      update_stress(ParticleStorage<dim> &particles);

    private:
      std::vector<Plane> planes;
    };

    /**
     * Make the face x[axis] = @p position of a block absorbing: the owned,
     * free particles within half a spacing of the outermost layer get
     * dashpots with the longitudinal and shear wave speeds @p c_l, @p c_s
     * (normal incidence is absorbed exactly by a continuum; an SPH surface
     * layer absorbs most of it, doc/contact.md). Returns how many.
     */
    template <int dim>
    unsigned int
    add_absorbing_face(ParticleStorage<dim> &particles,
                       int                   axis,
                       double                position,
                       double                spacing,
                       double                c_l,
                       double                c_s);

    /** "x=0.0" -> Plane; InputError naming @p entry otherwise. */
    Plane
    parse_plane(const std::string &text, int dim, const std::string &entry);
  } // namespace sph
} // namespace crater

#endif
