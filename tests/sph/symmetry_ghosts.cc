// Mirror ghosts of symmetry planes on every face of a small box, planes at 0
// and at L (L = 6 dx, list radius 2.64 dx). On a cell-centred lattice the
// mirrors must continue the lattice exactly: the ghosts are the lattice sites
// outside the box whose every coordinate lies within the radius of the box
// (corners and edges included, no duplicates), and each ghost's velocity is
// its source's with one sign flip per plane crossed. Guards the bug fixed on
// 2026-12-15: ghosts were placed only after all planes had been processed,
// so planes away from the origin left their corners empty (doc/jh2.md).

#include <crater/sph/boundary.h>
#include <crater/sph/particles.h>

#include <cmath>
#include <map>

#include "../tests.h"

using namespace crater_tests;

template <int dim>
void
test_dim()
{
  using Vec            = crater::sph::Vec<dim>;
  const int         n  = 6;
  const double      dx = 1.0, L = n * dx, radius = 2.64 * dx;
  const std::string name = std::to_string(dim) + "D";

  crater::sph::ParticleStorage<dim> P;
  auto                              velocity = [](const Vec &x) {
    Vec v;
    for (int a = 0; a < dim; ++a)
      v[a] = std::sin(1.3 * x[0] + 0.7 * a) + x[a] * x[(a + 1) % dim];
    return v;
  };
  const int n_total = dim == 2 ? n * n : n * n * n;
  for (int k = 0; k < n_total; ++k)
    {
      Vec x;
      for (int a = 0, kk = k; a < dim; ++a, kk /= n)
        x[a] = (kk % n + 0.5) * dx;
      P.add_particle(x, velocity(x), 1.0, 1.0, false, 0);
    }
  std::vector<crater::sph::Plane> planes;
  for (int a = 0; a < dim; ++a)
    {
      planes.push_back({a, 0.0});
      planes.push_back({a, L});
    }
  crater::sph::SymmetryPlanes<dim>(planes).make_ghosts(P, radius);

  // Expected: lattice sites with every coordinate in (-radius, L + radius),
  // at least one outside [0, L]. Count them per axis.
  int per_axis = 0;
  for (int i = -10; i < n + 10; ++i)
    {
      const double c = (i + 0.5) * dx;
      if (c > -radius && c < L + radius)
        ++per_axis;
    }
  const int expected = static_cast<int>(std::pow(per_axis, dim)) - n_total;
  check(name + ": one ghost per lattice site within the radius of the box",
        static_cast<int>(P.n_ghost()) == expected,
        std::to_string(P.n_ghost()) + " ghosts, " + std::to_string(expected)
          + " expected");

  // Each ghost on a lattice site outside the box, no site twice, velocity
  // mirrored once per plane crossed.
  std::map<std::vector<long>, int> seen;
  bool on_sites = true, near = true, velocities = true;
  for (unsigned int g = P.n_owned; g < P.size(); ++g)
    {
      std::vector<long> key(dim);
      Vec               source = P.x[g], v = velocity(source);
      bool              outside = false;
      for (int a = 0; a < dim; ++a)
        {
          const double c     = P.x[g][a] / dx - 0.5;
          key[a]             = std::lround(c);
          on_sites           = on_sites && std::abs(c - key[a]) < 1e-12;
          const double c_a   = P.x[g][a];
          const bool   below = (c_a < 0), above = (c_a > L);
          near    = near && c_a > -radius && c_a < L + radius;
          outside = outside || below || above;
          if (below)
            source[a] = -P.x[g][a];
          if (above)
            source[a] = 2 * L - P.x[g][a];
        }
      on_sites = on_sites && outside;
      ++seen[key];
      v = velocity(source);
      for (int a = 0; a < dim; ++a)
        {
          const double sign = (P.x[g][a] < 0 || P.x[g][a] > L) ? -1.0 : 1.0;
          velocities        = velocities
                       && std::abs(P.v[g][a] - sign * v[a])
                            <= 1e-12 * (1 + std::abs(v[a]));
        }
    }
  bool unique = true;
  for (const auto &s : seen)
    unique = unique && s.second == 1;
  check(name + ": every ghost on a lattice site outside the box", on_sites);
  check(name + ": every ghost within the radius of the box", near);
  check(name + ": no site has two ghosts", unique);
  check(name + ": ghost velocity = source velocity, mirrored per plane",
        velocities);
}

int
main()
{
  test_dim<2>();
  test_dim<3>();
  return finish();
}
