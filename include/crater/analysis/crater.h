#ifndef crater_analysis_crater_h
#define crater_analysis_crater_h

#include <crater/sph/particles.h>

#include <functional>
#include <vector>

namespace crater
{
  namespace analysis
  {
    /** The crater left in a glass block (doc/erosion.md defines each). */
    struct CraterProfile
    {
      double depth            = 0; //< deepest drop of the top layer (m)
      double width            = 0; //< flagged region around the deepest point
      double transverse_width = 0; //< across an oblique track (= width else)
      double depression_width = 0; //< width without removed material (m)
      double reference_drop   = 0; //< far-field level of the top layer (m)
      double damaged_volume   = 0; //< fully damaged, modelled part (m^3)
      double cracked_volume   = 0; //< of which failed in tension (m^3)
      double removed_volume   = 0; //< lifted out or detached (m^3)
      double detached_volume  = 0; //< of which left the block (m^3)
      double volume           = 0; //< opened below the surface (m^3)
      double damage_depth     = 0; //< deepest attached failed particle (m)
      /** 3D: the opened region around the deepest point (the top layer's
       * particles dropped by more than 5% of the depth or removed,
       * connected through lattice neighbours): its largest extent (the
       * Feret diameter of its cells, one spacing each), its smallest
       * extent (the breadth, across an elongated groove) and area. A
       * polyhedron's crater is not round: these are its widths. An edge's
       * groove can run past the block: @p footprint_at_side says the region
       * reaches the top layer's outermost ring, and its extents are then
       * lower bounds. */
      double footprint_width   = 0;     //< m
      double footprint_breadth = 0;     //< m
      double footprint_area    = 0;     //< m^2
      bool   footprint_at_side = false; //< reaches the block's side
      /** False when the deepest drop is below the stated minimum and no
       * material was removed: no crater, and no width (all widths 0). */
      bool found = false;
    };

    /**
     * Measure the crater of a block whose surface was the plane x_{dim-1} = 0
     * with the lattice's top layer (spacing @p dx) centred at -dx/2, from the
     * owned particles' reference and current positions and damage:
     * - removed: fully damaged particles lifted more than dx/2 above the
     *   surface, and every particle no longer attached to the block
     *   (detached): particles closer than 1.5 dx touch, and bond if neither
     *   failed; the block is the largest set of bonded particles; an intact
     *   particle is attached if it bonds to it, a failed one if it touches
     *   what touches it (fragments, chips and ejecta are detached, the
     *   rubble lying in the crater is not);
     * - the top layer's drop is measured from its level far from the impact
     *   (the particles within 20% of the block's sides, for a normal impact
     *   the ring 0.8 W < r <= W; a block that rings or drifts as a whole is
     *   not a crater); the depth is the largest drop;
     * - the width is that of the region around the deepest point where the
     *   surface dropped by more than 5% of the depth (or, for the width,
     *   lost its material), read off a profile of one point per bin one
     *   lattice row wide, its edge interpolated where the profile crosses
     *   that level: by the distance from the impact axis for a normal impact
     *   (the bins' medians; width = twice the edge), along x for an oblique
     *   one (each row's deepest particle; the extent between the edges), and
     *   across it by |y| (twice the edge).
     * The crater's volume is what it opened below the far-field level: the
     * top layer's drop where it exceeds 5% of the depth, times the area
     * each of its particles covers (its volume over dx), plus the removed
     * material.
     * Volumes use the reference density @p rho0 and are those of the
     * modelled part (divide by a symmetry fraction for the whole block).
     * A depth below @p min_depth (m) with nothing removed is no crater:
     * a dent of a few nanometres would otherwise read as wide as the
     * block, since 5% of it lies in the far field's ringing.
     */
    template <int dim>
    CraterProfile
    measure_crater(const sph::ParticleStorage<dim> &particles,
                   double                           dx,
                   double                           rho0,
                   bool                             normal_impact,
                   double                           min_depth = 0,
                   const std::vector<bool>         *gone      = nullptr);

    /** The extents of an opened region of the top layer. */
    struct Footprint
    {
      double width   = 0;     //< largest extent (m)
      double breadth = 0;     //< smallest extent (m; the width in 2D)
      double area    = 0;     //< m^2 (in 2D a length, m)
      bool   at_side = false; //< holds a site of the layer's outer ring
    };

    /**
     * From the top-layer particle @p deepest, every particle of @p top
     * that is @p opened and joined to it through such particles one lattice
     * step apart (reference positions; diagonals count): its largest and
     * smallest extent over 360 directions of half a degree (the cells'
     * extent: the centres' plus one spacing @p dx), its area (a spacing
     * squared a particle) and whether it reaches the layer's outermost ring
     * (then its extents are lower bounds). In 2D the extent along x.
     */
    template <int dim>
    Footprint
    opened_footprint(const sph::ParticleStorage<dim>         &particles,
                     const std::vector<unsigned int>         &top,
                     unsigned int                             deepest,
                     double                                   dx,
                     const std::function<bool(unsigned int)> &opened);

    /**
     * The owned particles measure_crater() counts as removed: detached from
     * the block, or fully damaged and lifted more than @p dx / 2 above the
     * surface. @p attached, if given, receives the attached flags. The
     * particles flagged in @p gone (glass carried off, frozen where it
     * left the run) are removed and bond to nothing.
     */
    template <int dim>
    std::vector<bool>
    removed_particles(const sph::ParticleStorage<dim> &particles,
                      double                           dx,
                      std::vector<bool>               *attached = nullptr,
                      const std::vector<bool>         *gone     = nullptr);
  } // namespace analysis
} // namespace crater

#endif
