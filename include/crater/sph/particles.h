#ifndef crater_sph_particles_h
#define crater_sph_particles_h

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace crater
{
  class Checkpoint;

  namespace sph
  {
    template <int dim>
    using Vec = Eigen::Matrix<double, dim, 1>;
    template <int dim>
    using Mat = Eigen::Matrix<double, dim, dim>;

    /**
     * Particle state as a structure of arrays. Indices [0, n_owned) are the
     * particles this process advances; [n_owned, size()) are ghosts: copies
     * of owned particles (symmetry mirrors now, halo copies from other ranks
     * later) that only act as neighbours. Every array has size() entries so
     * a pair loop reads owned and ghost neighbours alike.
     *
     * For dim = 2 (plane strain) the deviatoric stress S holds the in-plane
     * part; the out-of-plane component is S_zz = -(S_xx + S_yy).
     */
    template <int dim>
    struct ParticleStorage
    {
      unsigned int n_owned = 0;

      // Kinematics.
      std::vector<Vec<dim>> x, v, a;
      std::vector<Vec<dim>> x_initial;
      std::vector<Vec<dim>> xsph; //< XSPH velocity correction (lagged)
      // Thermodynamic and mechanical state.
      std::vector<double>   m, rho, p, e, c;
      std::vector<Mat<dim>> S;
      // Material history (JH-2 and later models; zero for elastic).
      std::vector<double> damage, plastic_strain, bulking_pressure;
      // Tensile cracking (material::PointState; zero when unused).
      std::vector<double> tensile_damage, flaw_strain, tensile_strain_max,
        fracture_energy;                    //< fracture_energy: J/m^3
      std::vector<double> damage_driver;    //< nonlocal damage's own sum
      std::vector<double> flow_tension_max; //< sigma_1 / E since it flowed
      // Per-step work arrays.
      std::vector<Mat<dim>> L;     //< velocity gradient
      std::vector<Mat<dim>> B;     //< sigma C / rho^2 (C: gradient correction)
      std::vector<Mat<dim>> R;     //< artificial stress / rho^2
      std::vector<double>   e_dot; //< dissipative heating rate (AV, AS)
      // Bookkeeping.
      /** Prescribed motion: a fixed particle moves with its velocity v,
       * which forces never change (clamps at rest, moving grips). */
      std::vector<std::uint8_t> fixed;
      /** 1 for a particle in the outer layer of a free surface that carries
       * surface flaws (the impact face): it carries dx^(dim-1) of it. */
      std::vector<std::uint8_t> surface;
      /**
       * Absorbing boundary (Lysmer-Kuhlemeyer dashpots): owned particle i
       * on a face normal to @p axis gets a -= normal_rate v_n n +
       * shear_rate v_t, the traction rho c v of the missing half-space
       * over the particle's face area divided by its mass.
       */
      struct AbsorbingNode
      {
        unsigned int i           = 0;
        int          axis        = 0;
        double       normal_rate = 0; //< c_L / dx (1/s)
        double       shear_rate  = 0; //< c_S / dx (1/s)
      };
      std::vector<AbsorbingNode> absorbing;
      std::vector<unsigned int>  id;   //< stable particle number
      std::vector<int>           body; //< which body (ring 0/1, ...)

      // Ghost description: ghost k = n_owned + g is the mirror of
      // ghost_parent[g] (owned or earlier ghost) in plane ghost_axis[g] at
      // ghost_position[g], through the symmetry planes in the bits of
      // ghost_mask[g]; a halo copy of another rank's particle (Domain) has
      // ghost_axis[g] = -1 and mask 0. (mask, id) names every image alike on
      // any number of ranks: the neighbour lists are sorted by it.
      std::vector<unsigned int> ghost_parent;
      std::vector<int>          ghost_axis;
      std::vector<double>       ghost_position;
      std::vector<unsigned int> ghost_mask;

      unsigned int
      size() const
      {
        return static_cast<unsigned int>(x.size());
      }
      unsigned int
      n_ghost() const
      {
        return size() - n_owned;
      }
      /** The rank-independent name of particle or ghost k: its mirror
       * planes in the high word, its stable number in the low one. */
      std::uint64_t
      key(const unsigned int k) const
      {
        return k < n_owned ?
                 id[k] :
                 (std::uint64_t(ghost_mask[k - n_owned]) << 32) | id[k];
      }

      /** Append one owned particle (before any ghost exists). */
      void
      add_particle(const Vec<dim> &position,
                   const Vec<dim> &velocity,
                   double          mass,
                   double          density,
                   bool            is_fixed = false,
                   int             body_id  = 0);

      /** Drop all ghosts. */
      void
      clear_ghosts();

      /** Resize every array to n entries (new entries are zero). */
      void
      resize(unsigned int n);

      /** Room for n entries in every array, on transparent huge pages where
       * the system offers them: a scene that knows its count calls it
       * before add_particle(), so the arrays do not grow by doubling and the
       * pair loops' reads of 10^6 particles miss the TLB less. */
      void
      reserve(unsigned int n);

      /** The owned entries of every array (entries PREFIX + name): on one
       * rank, or of the whole glass gathered (Domain::gather), in the order
       * of the stable numbers, so any rank count can read them. */
      void
      save(Checkpoint &file, const std::string &prefix) const;
      /** This rank's owned particles back, picked by stable number from a
       * checkpoint of @p n_whole particles (InputError if it has another
       * count); the ghosts are dropped: the solver rebuilds them. */
      void
      load(const Checkpoint  &file,
           const std::string &prefix,
           unsigned long long n_whole);
    };

    /**
     * Call @p f(name, array) for every per-particle array of @p P, so that
     * resizing, checkpoints and the exchange between ranks cannot forget
     * one.
     */
    template <typename Storage, typename F>
    void
    for_each_array(Storage &P, F &&f)
    {
      f("x", P.x);
      f("v", P.v);
      f("a", P.a);
      f("x_initial", P.x_initial);
      f("xsph", P.xsph);
      f("m", P.m);
      f("rho", P.rho);
      f("p", P.p);
      f("e", P.e);
      f("c", P.c);
      f("S", P.S);
      f("damage", P.damage);
      f("plastic_strain", P.plastic_strain);
      f("bulking_pressure", P.bulking_pressure);
      f("tensile_damage", P.tensile_damage);
      f("flaw_strain", P.flaw_strain);
      f("tensile_strain_max", P.tensile_strain_max);
      f("fracture_energy", P.fracture_energy);
      f("damage_driver", P.damage_driver);
      f("flow_tension_max", P.flow_tension_max);
      f("L", P.L);
      f("B", P.B);
      f("R", P.R);
      f("e_dot", P.e_dot);
      f("fixed", P.fixed);
      f("surface", P.surface);
      f("id", P.id);
      f("body", P.body);
    }

    /**
     * The arrays a pair loop reads of a neighbour besides x, v and m: what
     * a ghost (mirror or halo copy) takes from its parent after the rates.
     */
    template <typename Storage, typename F>
    void
    for_each_stress_array(Storage &P, F &&f)
    {
      f(P.rho);
      f(P.p);
      f(P.c);
      f(P.e);
      f(P.damage);
      f(P.tensile_damage);
      f(P.plastic_strain);
      f(P.bulking_pressure);
      f(P.S);
      f(P.B);
      f(P.R);
      f(P.L);
    }
  } // namespace sph
} // namespace crater

#endif
