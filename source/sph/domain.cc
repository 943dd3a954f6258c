#include <crater/sph/domain.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <type_traits>

namespace crater
{
  namespace sph
  {
    namespace
    {
      void
      check(const int code, const char *what)
      {
        if (code != MPI_SUCCESS)
          throw std::runtime_error(std::string("MPI error in ") + what);
      }

      /**
       * Recursive coordinate bisection: split idx[begin, end) among ranks
       * [r0, r1) by cutting the longest side of its box at the count that
       * gives each half its ranks' share; ties on the cut coordinate go by
       * stable number, so every rank computes the same parts.
       */
      template <int dim>
      void
      bisect(const ParticleStorage<dim> &P,
             std::vector<unsigned int>  &idx,
             const std::size_t           begin,
             const std::size_t           end,
             const unsigned int          r0,
             const unsigned int          r1,
             std::vector<unsigned int>  &part)
      {
        if (r1 - r0 == 1 || end - begin == 0)
          {
            for (std::size_t k = begin; k < end; ++k)
              part[idx[k]] = r0;
            return;
          }
        Vec<dim> lo = P.x[idx[begin]], hi = lo;
        for (std::size_t k = begin; k < end; ++k)
          {
            lo = lo.cwiseMin(P.x[idx[k]]);
            hi = hi.cwiseMax(P.x[idx[k]]);
          }
        int axis = 0;
        for (int d = 1; d < dim; ++d)
          if (hi[d] - lo[d] > hi[axis] - lo[axis])
            axis = d;
        const unsigned int left_ranks = (r1 - r0) / 2;
        const std::size_t  mid = begin + (end - begin) * left_ranks / (r1 - r0);
        std::nth_element(idx.begin() + begin,
                         idx.begin() + mid,
                         idx.begin() + end,
                         [&](const unsigned int a, const unsigned int b) {
                           return P.x[a][axis] < P.x[b][axis]
                                  || (P.x[a][axis] == P.x[b][axis]
                                      && P.id[a] < P.id[b]);
                         });
        bisect(P, idx, begin, mid, r0, r0 + left_ranks, part);
        bisect(P, idx, mid, end, r0 + left_ranks, r1, part);
      }

      /** Distance from @p x to the box [lo, hi] (0 inside). */
      template <int dim>
      double
      box_distance(const Vec<dim> &x, const double *lo, const double *hi)
      {
        double d2 = 0;
        for (int d = 0; d < dim; ++d)
          {
            const double out = std::max({lo[d] - x[d], x[d] - hi[d], 0.0});
            d2 += out * out;
          }
        return std::sqrt(d2);
      }
    } // namespace



    template <int dim>
    Domain<dim>::Domain(MPI_Comm comm)
      : comm(comm)
    {
      int r = 0, n = 1;
      check(MPI_Comm_rank(comm, &r), "MPI_Comm_rank");
      check(MPI_Comm_size(comm, &n), "MPI_Comm_size");
      my_rank = r;
      ranks   = n;
    }



    template <int dim>
    void
    Domain<dim>::distribute(ParticleStorage<dim> &P)
    {
      if (P.n_ghost() != 0)
        throw std::logic_error("Domain::distribute() after ghosts were made");
      global_count = P.n_owned;
      owned_count  = P.n_owned;
      if (ranks == 1)
        return;
      const unsigned int        n = P.n_owned;
      std::vector<unsigned int> idx(n), part(n, 0);
      std::iota(idx.begin(), idx.end(), 0u);
      bisect(P, idx, 0, n, 0, ranks, part);

      // Rank 0 keeps who owns what, for gather().
      if (my_rank == 0)
        {
          owned_counts.assign(ranks, 0);
          for (unsigned int i = 0; i < n; ++i)
            ++owned_counts[part[i]];
          std::vector<int> fill(ranks, 0);
          for (unsigned int r = 1; r < ranks; ++r)
            fill[r] = fill[r - 1] + owned_counts[r - 1];
          owned_ids.resize(n);
          for (unsigned int i = 0; i < n; ++i)
            owned_ids[fill[part[i]]++] = P.id[i];
        }
      // This rank's particles, in index order (= stable number: scenes
      // number particles as they add them).
      std::vector<unsigned int> keep;
      std::vector<int>          local(n, -1);
      for (unsigned int i = 0; i < n; ++i)
        if (part[i] == my_rank)
          {
            local[i] = static_cast<int>(keep.size());
            keep.push_back(i);
          }
      for_each_array(P, [&](const char *, auto &array) {
        std::decay_t<decltype(array)> mine(keep.size());
        for (std::size_t k = 0; k < keep.size(); ++k)
          mine[k] = array[keep[k]];
        array.swap(mine);
      });
      P.n_owned = owned_count = static_cast<unsigned int>(keep.size());
      for (unsigned int i = 0; i < n; ++i)
        first_row += part[i] < my_rank;
      std::vector<typename ParticleStorage<dim>::AbsorbingNode> absorbing;
      for (auto node : P.absorbing)
        if (local[node.i] >= 0)
          {
            node.i = static_cast<unsigned int>(local[node.i]);
            absorbing.push_back(node);
          }
      P.absorbing.swap(absorbing);
    }



    template <int dim>
    void
    Domain<dim>::make_halo(ParticleStorage<dim>     &P,
                           const double              radius,
                           const std::vector<Plane> &planes)
    {
      halo_count = 0;
      if (ranks == 1)
        return;
      if (P.n_ghost() != 0)
        throw std::logic_error("Domain::make_halo() with ghosts present");
      // Every rank's box of owned particles (an empty rank: an empty box).
      std::vector<double> box(2 * dim), boxes(2 * dim * ranks);
      for (int d = 0; d < dim; ++d)
        {
          box[d]       = std::numeric_limits<double>::max();
          box[dim + d] = -std::numeric_limits<double>::max();
        }
      for (unsigned int i = 0; i < P.n_owned; ++i)
        for (int d = 0; d < dim; ++d)
          {
            box[d]       = std::min(box[d], P.x[i][d]);
            box[dim + d] = std::max(box[dim + d], P.x[i][d]);
          }
      check(MPI_Allgather(box.data(),
                          2 * dim,
                          MPI_DOUBLE,
                          boxes.data(),
                          2 * dim,
                          MPI_DOUBLE,
                          comm),
            "MPI_Allgather (boxes)");

      // What goes where: a particle whose position, or one of the mirror
      // images SymmetryPlanes makes of it, is within the radius of a box.
      // (A hair wider than the lists' test: a copy too many is harmless.)
      const double reach = radius * (1 + 1e-9);
      send.assign(ranks, {});
      std::vector<Vec<dim>> images;
      for (unsigned int i = 0; i < P.n_owned; ++i)
        {
          images.assign(1, P.x[i]);
          for (const Plane &plane : planes)
            for (std::size_t k = 0, n = images.size(); k < n; ++k)
              if (std::abs(images[k][plane.axis] - plane.position) < radius)
                {
                  Vec<dim> y    = images[k];
                  y[plane.axis] = 2.0 * plane.position - y[plane.axis];
                  images.push_back(y);
                }
          for (unsigned int r = 0; r < ranks; ++r)
            {
              if (r == my_rank)
                continue;
              const double *lo = &boxes[2 * dim * r], *hi = lo + dim;
              for (const auto &y : images)
                if (box_distance<dim>(y, lo, hi) < reach)
                  {
                    send[r].push_back(i);
                    break;
                  }
            }
        }
      std::vector<int> send_counts(ranks);
      for (unsigned int r = 0; r < ranks; ++r)
        send_counts[r] = static_cast<int>(send[r].size());
      receive_counts.assign(ranks, 0);
      check(MPI_Alltoall(send_counts.data(),
                         1,
                         MPI_INT,
                         receive_counts.data(),
                         1,
                         MPI_INT,
                         comm),
            "MPI_Alltoall (halo counts)");
      halo_count
        = std::accumulate(receive_counts.begin(), receive_counts.end(), 0u);
      const unsigned int n0 = P.n_owned;
      P.resize(n0 + halo_count);
      P.ghost_parent.assign(halo_count, std::numeric_limits<unsigned>::max());
      P.ghost_axis.assign(halo_count, -1);
      P.ghost_position.assign(halo_count, 0.0);
      P.ghost_mask.assign(halo_count, 0u);
      exchange(P, [&P](auto &&f) {
        for_each_array(P, [&f](const char *, auto &array) { f(array); });
      });
    }



    template <int dim>
    template <typename Visit>
    void
    Domain<dim>::exchange(ParticleStorage<dim> &P, Visit &&visit) const
    {
      if (ranks == 1)
        return;
      std::size_t stride = 0; // bytes a particle takes
      visit([&stride](auto &array) {
        stride += sizeof(typename std::decay_t<decltype(array)>::value_type);
      });
      // Counted in particles (a type of one particle's bytes), so that
      // the counts stay far below what an int holds.
      std::vector<int> send_n(ranks), send_at(ranks), receive_at(ranks);
      int              total_send = 0, total_receive = 0;
      for (unsigned int r = 0; r < ranks; ++r)
        {
          send_n[r]  = static_cast<int>(send[r].size());
          send_at[r] = total_send;
          total_send += send_n[r];
          receive_at[r] = total_receive;
          total_receive += receive_counts[r];
        }
      std::vector<char> out(std::size_t(total_send) * stride),
        in(std::size_t(total_receive) * stride);
      char *o = out.data();
      for (unsigned int r = 0; r < ranks; ++r)
        for (const unsigned int i : send[r])
          visit([&](auto &array) {
            using T = typename std::decay_t<decltype(array)>::value_type;
            std::memcpy(o, &array[i], sizeof(T));
            o += sizeof(T);
          });
      MPI_Datatype particle;
      check(MPI_Type_contiguous(static_cast<int>(stride), MPI_BYTE, &particle),
            "MPI_Type_contiguous");
      check(MPI_Type_commit(&particle), "MPI_Type_commit");
      check(MPI_Alltoallv(out.data(),
                          send_n.data(),
                          send_at.data(),
                          particle,
                          in.data(),
                          receive_counts.data(),
                          receive_at.data(),
                          particle,
                          comm),
            "MPI_Alltoallv (halo)");
      MPI_Type_free(&particle);
      const char *c = in.data();
      for (unsigned int k = 0; k < halo_count; ++k)
        visit([&](auto &array) {
          using T = typename std::decay_t<decltype(array)>::value_type;
          std::memcpy(&array[P.n_owned + k], c, sizeof(T));
          c += sizeof(T);
        });
    }



    template <int dim>
    void
    Domain<dim>::update_halo_kinematics(ParticleStorage<dim> &P) const
    {
      exchange(P, [&P](auto &&f) {
        f(P.x);
        f(P.v);
      });
    }



    template <int dim>
    void
    Domain<dim>::update_halo_stress(ParticleStorage<dim> &P) const
    {
      exchange(P, [&P](auto &&f) { for_each_stress_array(P, f); });
    }



    template <int dim>
    double
    Domain<dim>::max(const double value) const
    {
      if (ranks == 1)
        return value;
      double r = value;
      check(MPI_Allreduce(&value, &r, 1, MPI_DOUBLE, MPI_MAX, comm),
            "MPI_Allreduce (max)");
      return r;
    }



    template <int dim>
    double
    Domain<dim>::min(const double value) const
    {
      if (ranks == 1)
        return value;
      double r = value;
      check(MPI_Allreduce(&value, &r, 1, MPI_DOUBLE, MPI_MIN, comm),
            "MPI_Allreduce (min)");
      return r;
    }



    template <int dim>
    void
    Domain<dim>::sum(std::vector<double> &values) const
    {
      if (ranks == 1 || values.empty())
        return;
      check(MPI_Allreduce(MPI_IN_PLACE,
                          values.data(),
                          static_cast<int>(values.size()),
                          MPI_DOUBLE,
                          MPI_SUM,
                          comm),
            "MPI_Allreduce (sum)");
    }



    template <int dim>
    unsigned long long
    Domain<dim>::sum(const unsigned long long value) const
    {
      if (ranks == 1)
        return value;
      unsigned long long r = value;
      check(MPI_Allreduce(&value, &r, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm),
            "MPI_Allreduce (sum)");
      return r;
    }



    template <int dim>
    bool
    Domain<dim>::any(const bool value) const
    {
      if (ranks == 1)
        return value;
      int v = value ? 1 : 0, r = 0;
      check(MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_MAX, comm),
            "MPI_Allreduce (any)");
      return r != 0;
    }



    template <int dim>
    bool
    Domain<dim>::broadcast(const bool value) const
    {
      if (ranks == 1)
        return value;
      int v = value ? 1 : 0;
      check(MPI_Bcast(&v, 1, MPI_INT, 0, comm), "MPI_Bcast (decision)");
      return v != 0;
    }



    template <int dim>
    std::vector<double>
    Domain<dim>::all_gather(const std::vector<double> &local) const
    {
      if (ranks == 1)
        return local;
      const int        n = static_cast<int>(local.size());
      std::vector<int> counts(ranks), at(ranks, 0);
      check(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm),
            "MPI_Allgather (counts)");
      for (unsigned int r = 1; r < ranks; ++r)
        at[r] = at[r - 1] + counts[r - 1];
      std::vector<double> all(at[ranks - 1] + counts[ranks - 1]);
      check(MPI_Allgatherv(local.data(),
                           n,
                           MPI_DOUBLE,
                           all.data(),
                           counts.data(),
                           at.data(),
                           MPI_DOUBLE,
                           comm),
            "MPI_Allgatherv");
      return all;
    }



    template <int dim>
    std::string
    Domain<dim>::first_message(const long long    key,
                               const std::string &message) const
    {
      if (ranks == 1)
        return message;
      long long mine = key < 0 ? LLONG_MAX : key, first = mine;
      check(MPI_Allreduce(&mine, &first, 1, MPI_LONG_LONG, MPI_MIN, comm),
            "MPI_Allreduce (message key)");
      if (first == LLONG_MAX)
        return "";
      int speaker = (mine == first) ? static_cast<int>(my_rank) : INT_MAX,
          from    = 0;
      check(MPI_Allreduce(&speaker, &from, 1, MPI_INT, MPI_MIN, comm),
            "MPI_Allreduce (message rank)");
      int length = static_cast<int>(message.size());
      check(MPI_Bcast(&length, 1, MPI_INT, from, comm), "MPI_Bcast");
      std::string text = static_cast<int>(my_rank) == from ?
                           message :
                           std::string(static_cast<std::size_t>(length), ' ');
      check(MPI_Bcast(text.data(), length, MPI_CHAR, from, comm), "MPI_Bcast");
      return text;
    }



    template <int dim>
    template <typename T>
    std::vector<T>
    Domain<dim>::gather_owned(const std::vector<T> &local,
                              const unsigned int    n_owned) const
    {
      if (ranks == 1)
        return std::vector<T>(local.begin(), local.begin() + n_owned);
      // Counted in entries (a type of one entry's bytes).
      std::vector<int> at(ranks, 0);
      std::vector<T>   all;
      if (my_rank == 0)
        {
          for (unsigned int r = 1; r < ranks; ++r)
            at[r] = at[r - 1] + owned_counts[r - 1];
          all.resize(global_count);
        }
      MPI_Datatype entry;
      check(MPI_Type_contiguous(static_cast<int>(sizeof(T)), MPI_BYTE, &entry),
            "MPI_Type_contiguous");
      check(MPI_Type_commit(&entry), "MPI_Type_commit");
      check(MPI_Gatherv(local.data(),
                        static_cast<int>(n_owned),
                        entry,
                        all.data(),
                        owned_counts.data(),
                        at.data(),
                        entry,
                        0,
                        comm),
            "MPI_Gatherv");
      MPI_Type_free(&entry);
      if (my_rank != 0)
        return {};
      std::vector<T> ordered(global_count);
      for (std::size_t k = 0; k < all.size(); ++k)
        ordered[owned_ids[k]] = all[k];
      return ordered;
    }



    template <int dim>
    void
    Domain<dim>::gather(const ParticleStorage<dim> &P,
                        ParticleStorage<dim>       &whole,
                        const bool                  every_rank) const
    {
      whole = ParticleStorage<dim>();
      if (ranks == 1)
        throw std::logic_error("Domain::gather() on one rank: use P itself");
      // The arrays of @p whole in the order for_each_array names them.
      std::vector<void *> targets;
      for_each_array(whole, [&](const char *, auto &array) {
        targets.push_back(&array);
      });
      std::size_t next = 0;
      for_each_array(P, [&](const char *, const auto &array) {
        using A   = std::decay_t<decltype(array)>;
        A &target = *static_cast<A *>(targets[next++]);
        target    = gather_owned(array, P.n_owned);
        if (every_rank)
          {
            // Rank 0's ordered copy, byte for byte (every array holds
            // trivially copyable entries), in pieces below INT_MAX.
            target.resize(global_count);
            char             *bytes = reinterpret_cast<char *>(target.data());
            const std::size_t total = global_count * sizeof(target[0]);
            constexpr std::size_t piece = std::size_t(1) << 30;
            for (std::size_t at = 0; at < total; at += piece)
              check(MPI_Bcast(bytes + at,
                              static_cast<int>(std::min(piece, total - at)),
                              MPI_BYTE,
                              0,
                              comm),
                    "MPI_Bcast (the whole glass)");
          }
      });
      if (my_rank == 0 || every_rank)
        whole.n_owned = static_cast<unsigned int>(global_count);
    }



    template class Domain<2>;
    template class Domain<3>;
#define CRATER_GATHER(dim, T)                                               \
  template std::vector<T> Domain<dim>::gather_owned(const std::vector<T> &, \
                                                    unsigned int) const;
    CRATER_GATHER(2, double)
    CRATER_GATHER(3, double)
    CRATER_GATHER(2, Vec<2>)
    CRATER_GATHER(3, Vec<3>)
#undef CRATER_GATHER
  } // namespace sph
} // namespace crater
