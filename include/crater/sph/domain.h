#ifndef crater_sph_domain_h
#define crater_sph_domain_h

#include <crater/sph/boundary.h>
#include <crater/sph/particles.h>

#include <cstdint>
#include <mpi.h>
#include <string>
#include <vector>

namespace crater
{
  namespace sph
  {
    /**
     * The glass divided among MPI ranks (doc/parallel.md). Every rank builds
     * the whole problem; distribute() keeps this rank's share, chosen once by
     * recursive coordinate bisection of the initial positions into parts of
     * equal count (every particle costs the same). Ownership never changes:
     * state kept beside the particles (friction history, dashpots) stays
     * where it is, and a particle that moves away from its part only widens
     * its rank's box and so its neighbours' halos. At every list build
     * make_halo() copies the owned particles that lie within the list
     * radius of another rank's box, directly or through a symmetry mirror;
     * between builds update_halo_*() refresh what the pair loops read, at
     * the same places where the mirrors are refreshed.
     *
     * With the neighbour lists sorted by ParticleStorage::key, each owned
     * particle sees the same neighbours in the same order on any number of
     * ranks, so a run's particles and impactor are bit-identical; sums over
     * particles (energies) differ only by rounding.
     *
     * On one rank (the default) every function is the identity and costs
     * nothing.
     */
    template <int dim>
    class Domain
    {
    public:
      /** One rank, no communication. */
      Domain() = default;
      /** The ranks of @p comm (MPI initialised). */
      explicit Domain(MPI_Comm comm);

      unsigned int
      rank() const
      {
        return my_rank;
      }
      unsigned int
      n_ranks() const
      {
        return ranks;
      }
      bool
      is_root() const
      {
        return my_rank == 0;
      }
      /** The communicator (MPI_COMM_NULL on one rank without MPI). */
      MPI_Comm
      communicator() const
      {
        return comm;
      }
      /** Owned particles of the ranks before this one (its first row in a
       * file the ranks write together). */
      unsigned long long
      offset() const
      {
        return first_row;
      }
      /** Owned particles of all ranks. */
      unsigned long long
      n_global() const
      {
        return global_count;
      }

      /**
       * Keep this rank's part of @p P, the whole problem built alike on
       * every rank (no ghosts yet): owned particles in the order of their
       * stable numbers, absorbing nodes renumbered.
       */
      void
      distribute(ParticleStorage<dim> &P);

      /**
       * Append (after clear_ghosts()) copies of the owned particles of other
       * ranks that are, or have a mirror in @p planes that is, within
       * @p radius of this rank's box of owned particles.
       */
      void
      make_halo(ParticleStorage<dim>     &P,
                double                    radius,
                const std::vector<Plane> &planes);
      unsigned int
      n_halo() const
      {
        return halo_count;
      }
      /** Positions and velocities of the halo copies, from their owners. */
      void
      update_halo_kinematics(ParticleStorage<dim> &P) const;
      /** Density, pressure, stress, history and the pair-loop tensors. */
      void
      update_halo_stress(ParticleStorage<dim> &P) const;

      double
      max(double value) const;
      double
      min(double value) const;
      /** Sums of @p values over the ranks, entry by entry (in place). */
      void
      sum(std::vector<double> &values) const;
      unsigned long long
      sum(unsigned long long value) const;
      bool
      any(bool value) const;
      /** Rank 0's @p value on every rank (what rank 0 decides). */
      bool
      broadcast(bool value) const;
      /** Everyone's @p local, rank after rank. */
      std::vector<double>
      all_gather(const std::vector<double> &local) const;
      /**
       * The message of the smallest @p key over the ranks ("" and key -1:
       * nothing to say), on every rank.
       */
      std::string
      first_message(long long key, const std::string &message) const;

      /**
       * The owned particles of every rank into @p whole on rank 0, in the
       * order of their stable numbers (as the one-rank run has them);
       * @p whole is left empty on the other ranks, or, with
       * @p every_rank, is the same on every rank (for what all ranks must
       * decide alike from the glass). A collective call.
       */
      void
      gather(const ParticleStorage<dim> &P,
             ParticleStorage<dim>       &whole,
             bool                        every_rank = false) const;
      /**
       * The first @p n_owned entries of @p local (one per owned particle)
       * of every rank, on rank 0 in the order of the stable numbers (one
       * rank: those entries); empty on the other ranks. Collective; T: an
       * arithmetic type or a fixed-size Eigen object (instantiated in
       * domain.cc).
       */
      template <typename T>
      std::vector<T>
      gather_owned(const std::vector<T> &local, unsigned int n_owned) const;

    private:
      MPI_Comm           comm         = MPI_COMM_NULL;
      unsigned int       my_rank      = 0;
      unsigned int       ranks        = 1;
      unsigned int       halo_count   = 0;
      unsigned int       owned_count  = 0;
      unsigned long long global_count = 0;
      unsigned long long first_row    = 0;
      /** Rank 0: the stable numbers each rank owns, rank after rank. */
      std::vector<unsigned int> owned_ids;
      std::vector<int>          owned_counts;
      /** Halo: owned indices sent to each rank; copies received from each. */
      std::vector<std::vector<unsigned int>> send;
      std::vector<int>                       receive_counts;

      /** Send the arrays @p visit names from the send lists into the halo
       * slots (@p visit(f) calls f(array) for each). */
      template <typename Visit>
      void
      exchange(ParticleStorage<dim> &P, Visit &&visit) const;
    };
  } // namespace sph
} // namespace crater

#endif
