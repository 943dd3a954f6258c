// The lattice loop every scene lays its particles out with
// (sph::for_each_lattice_site): every site of the index box exactly once, x
// fastest and the last axis slowest, negative lower bounds (fixed layers
// outside a block) included, nothing for an empty box.

#include <crater/sph/lattice.h>

#include <set>
#include <vector>

#include "../tests.h"

using namespace crater_tests;

template <int dim>
void
box(const std::array<int, dim> &lo, const std::array<int, dim> &hi)
{
  std::vector<std::array<int, dim>> seen;
  crater::sph::for_each_lattice_site<dim>(
    lo, hi, [&](const std::array<int, dim> &i) { seen.push_back(i); });
  long expected = 1;
  for (int d = 0; d < dim; ++d)
    expected *= std::max(0, hi[d] - lo[d]);
  // The same order as nested loops, the last axis outermost.
  std::vector<std::array<int, dim>> nested;
  if (expected > 0)
    {
      std::array<int, dim> i = lo;
      if constexpr (dim == 2)
        for (i[1] = lo[1]; i[1] < hi[1]; ++i[1])
          for (i[0] = lo[0]; i[0] < hi[0]; ++i[0])
            nested.push_back(i);
      else
        for (i[2] = lo[2]; i[2] < hi[2]; ++i[2])
          for (i[1] = lo[1]; i[1] < hi[1]; ++i[1])
            for (i[0] = lo[0]; i[0] < hi[0]; ++i[0])
              nested.push_back(i);
    }
  const std::set<std::array<int, dim>> unique(seen.begin(), seen.end());
  std::string                          name = std::to_string(dim) + "D box";
  for (int d = 0; d < dim; ++d)
    name += " [" + std::to_string(lo[d]) + "," + std::to_string(hi[d]) + ")";
  check(name + ": " + std::to_string(expected) + " sites, each once, x fastest",
        static_cast<long>(seen.size()) == expected
          && static_cast<long>(unique.size()) == expected && seen == nested,
        std::to_string(seen.size()) + " visits");
}

int
main()
{
  box<2>({0, 0}, {4, 3});
  box<2>({-3, 0}, {5, 2});
  box<3>({0, 0, -3}, {3, 4, 5});
  box<3>({0, 0, 0}, {3, 0, 2});
  return finish();
}
