#include <crater/sph/nonlocal.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crater
{
  namespace sph
  {
    template <int dim>
    NonlocalAverage<dim>::NonlocalAverage(const ParticleStorage<dim> &P,
                                          const double                length,
                                          const Geometry              geometry,
                                          const std::vector<Plane>   &symmetry,
                                          const double                rho0)
      : X(P.x_initial)
      , l(length)
      , l2(length * length)
      , geometry(geometry)
      , n(P.n_owned)
    {
      if (!(length > 0))
        throw std::logic_error("NonlocalAverage: the length must be > 0");
      // A ring's volume element is dA r dtheta: the ring mass over 2 pi rho0
      // is dA r, and the angle integral is done in weight(). A plane-strain
      // particle's mass is per unit thickness.
      volume_factor.resize(n);
      for (unsigned int j = 0; j < n; ++j)
        volume_factor[j] = geometry == Geometry::axisymmetric ?
                             P.m[j] / (2 * M_PI * rho0) :
                             P.m[j] / rho0;
      if (geometry != Geometry::axisymmetric)
        planes = symmetry;

      // Cells of edge l (at least 1/200 of the body, so that a tiny l in a
      // large body does not ask for 10^12 cells).
      Vec<dim> lo = Vec<dim>::Constant(1e300), hi = Vec<dim>::Constant(-1e300);
      for (unsigned int j = 0; j < n; ++j)
        {
          lo = lo.cwiseMin(X[j]);
          hi = hi.cwiseMax(X[j]);
        }
      cell_size           = std::max(l, (hi - lo).maxCoeff() / 200);
      origin              = lo;
      std::size_t n_total = 1;
      for (int a = 0; a < dim; ++a)
        {
          n_cells[a] = n > 0 ? int((hi[a] - lo[a]) / cell_size) + 1 : 1;
          n_total *= n_cells[a];
        }
      // Counting sort by cell, stable: particles of a cell in index order.
      particle_cell.resize(n);
      cell_start.assign(n_total + 1, 0);
      for (unsigned int j = 0; j < n; ++j)
        {
          int c[dim];
          cell_of(X[j], c);
          std::size_t k = 0;
          for (int a = dim - 1; a >= 0; --a)
            k = k * n_cells[a] + std::clamp(c[a], 0, n_cells[a] - 1);
          particle_cell[j] = k;
          ++cell_start[k + 1];
        }
      for (std::size_t k = 0; k < n_total; ++k)
        cell_start[k + 1] += cell_start[k];
      cell_particles.resize(n);
      std::vector<unsigned int> fill(cell_start.begin(), cell_start.end() - 1);
      for (unsigned int j = 0; j < n; ++j)
        cell_particles[fill[particle_cell[j]]++] = j;
      cell_has_source.assign(n_total, 0);
      weights.resize(n);
      has_weights.assign(n, 0);
    }



    template <int dim>
    void
    NonlocalAverage<dim>::cell_of(const Vec<dim> &x, int (&c)[dim]) const
    {
      for (int a = 0; a < dim; ++a)
        c[a] = int(std::floor((x[a] - origin[a]) / cell_size));
    }



    template <int dim>
    template <class F>
    void
    NonlocalAverage<dim>::for_each_near(const Vec<dim> &x, F &&f) const
    {
      int c[dim], lo[dim], hi[dim];
      cell_of(x, c);
      for (int a = 0; a < dim; ++a)
        {
          lo[a] = std::max(c[a] - 1, 0);
          hi[a] = std::min(c[a] + 1, n_cells[a] - 1);
          if (lo[a] > hi[a])
            return;
        }
      int k[3];
      for (k[2] = (dim == 3 ? lo[dim - 1] : 0);
           k[2] <= (dim == 3 ? hi[dim - 1] : 0);
           ++k[2])
        for (k[1] = lo[1]; k[1] <= hi[1]; ++k[1])
          for (k[0] = lo[0]; k[0] <= hi[0]; ++k[0])
            {
              std::size_t cell
                = dim == 3 ?
                    (std::size_t(k[2]) * n_cells[1] + k[1]) * n_cells[0]
                      + k[0] :
                    std::size_t(k[1]) * n_cells[0] + k[0];
              f(cell);
            }
    }



    template <int dim>
    unsigned int
    NonlocalAverage<dim>::images(const Vec<dim> &x, Vec<dim> (&out)[8]) const
    {
      const unsigned int k       = std::min<std::size_t>(planes.size(), 3);
      unsigned int       n_image = 0;
      for (unsigned int mask = 0; mask < (1u << k); ++mask)
        {
          Vec<dim> y    = x;
          bool     near = true;
          for (unsigned int p = 0; p < k; ++p)
            if (mask & (1u << p))
              {
                const Plane &pl = planes[p];
                near       = near && std::abs(x[pl.axis] - pl.position) < l;
                y[pl.axis] = 2 * pl.position - x[pl.axis];
              }
          if (near)
            out[n_image++] = y;
        }
      return n_image;
    }



    template <int dim>
    double
    NonlocalAverage<dim>::weight(const Vec<dim> &xi, const unsigned int j) const
    {
      const Vec<dim> &xj = X[j];
      if (geometry == Geometry::axisymmetric)
        {
          // d^2 = A - B cos(theta) around ring j; w = (alpha + beta cos)^2
          // where d < l, integrated over theta in closed form.
          const double ri = xi[0], rj = xj[0], dz = xi[1] - xj[1];
          const double alpha = 1 - (ri * ri + rj * rj + dz * dz) / l2;
          const double beta  = 2 * ri * rj / l2;
          if (alpha + beta <= 0)
            return 0;
          const double c0 = beta > 0 ? -alpha / beta : -2.0;
          const double t0 = c0 <= -1 ? M_PI : std::acos(c0);
          const double st = std::sin(t0), ct = std::cos(t0);
          const double I = 2 * alpha * alpha * t0 + 4 * alpha * beta * st
                           + beta * beta * (t0 + st * ct);
          return volume_factor[j] * I;
        }
      const double d2 = (xi - xj).squaredNorm();
      if (d2 >= l2)
        return 0;
      const double q = 1 - d2 / l2;
      if (dim == 2) // the prism through j along z: int w ds in closed form
        return volume_factor[j] * (16.0 / 15.0) * std::sqrt(l2 - d2) * q * q;
      return volume_factor[j] * q * q;
    }



    template <int dim>
    void
    NonlocalAverage<dim>::build_weights(const unsigned int i) const
    {
      Weights           &W = weights[i];
      Vec<dim>           img[8];
      const unsigned int n_image = images(X[i], img);
      for (unsigned int m = 0; m < n_image; ++m)
        for_each_near(img[m], [&](const std::size_t cell) {
          for (unsigned int k = cell_start[cell]; k < cell_start[cell + 1]; ++k)
            {
              const unsigned int j = cell_particles[k];
              const double       w = weight(img[m], j);
              if (w > 0)
                {
                  W.j.push_back(j);
                  W.w.push_back(w);
                  W.total += w;
                }
            }
        });
      has_weights[i] = 1;
    }



    template <int dim>
    bool
    NonlocalAverage<dim>::near_source(const Vec<dim> &x) const
    {
      bool near = false;
      for_each_near(x, [&](const std::size_t cell) {
        near = near || cell_has_source[cell];
      });
      return near;
    }



    template <int dim>
    void
    NonlocalAverage<dim>::average(const double *f, double *out) const
    {
      std::fill(cell_has_source.begin(), cell_has_source.end(), 0);
      bool any = false;
      for (unsigned int j = 0; j < n; ++j)
        if (f[j] > 0)
          {
            cell_has_source[particle_cell[j]] = 1;
            any                               = true;
          }
      if (!any)
        {
          std::fill(out, out + n, 0.0);
          return;
        }
#pragma omp parallel for schedule(dynamic, 256)
      for (unsigned int i = 0; i < n; ++i)
        {
          // Drivers never decrease: a particle once near a source stays
          // near one, and only the others need the cell scan.
          if (!has_weights[i])
            {
              Vec<dim>           img[8];
              const unsigned int n_image = images(X[i], img);
              bool               near    = false;
              for (unsigned int m = 0; m < n_image && !near; ++m)
                near = near_source(img[m]);
              if (!near)
                {
                  out[i] = 0;
                  continue;
                }
              build_weights(i);
            }
          const Weights &W   = weights[i];
          double         num = 0;
          for (std::size_t k = 0; k < W.j.size(); ++k)
            num += W.w[k] * f[W.j[k]];
          out[i] = W.total > 0 ? num / W.total : 0.0;
        }
    }

    template class NonlocalAverage<2>;
    template class NonlocalAverage<3>;
  } // namespace sph
} // namespace crater
