// The crater measurement (analysis::measure_crater) on drawn surfaces of
// known shape, lattice spacing 1, density 1 and unit masses:
// - a block that settled uniformly by 0.3: no crater, reference drop 0.3;
// - a spherical-cap dent d (1 - r^2/c^2) on a quarter block (normal impact)
//   over a uniform settling: depth at the lattice site nearest the axis,
//   volume the sites' drops beyond 5% of the depth (near pi c^2 d / 8),
//   width twice the radius where the drawn surface drops by 5% of the
//   depth; a ring of removed particles outside it widens the crater but not
//   the depression, and counts in the removed volume;
// - the cap with a fragment (four intact top particles lifted 3 spacings
//   clear), a stray particle (a jet run down past the block's bottom) and
//   two failed particles lying in the dent: the first two are detached and
//   removed (their volume counted, the stray's drop not read as the depth,
//   nor, failed, as the damage's depth), the rubble stays (touching what
//   touches the block);
// - an elliptical dent off the axis on a half block (oblique impact):
//   its extent along x and twice its half-width across at that level;
// - the same ellipse centred on a whole block, with one removed particle
//   far from it: the footprint (the opened region joined to the deepest
//   point) is the lattice sites inside the ellipse's 5% level, its area
//   their count (1e-12) and near pi a b times the level (3%), its width
//   the major axis at that level within one spacing; the far particle is
//   not part of it;
// - a 2D half block with a parabolic dent.
// Depths, volumes and levels are those of the lattice sites (to round-off,
// 1e-12). Widths are read off a profile of one point per lattice row,
// linear between rows: each edge within 0.3 spacing of the drawn surface's
// crossing (these dents end in a kink just past it, the worst case for the
// chord; the old lattice-site rule was off by up to 0.85 spacing an edge);
// the outer edge of removed material within half a spacing of the
// outermost removed site.

#include <crater/analysis/crater.h>

#include <cmath>
#include <functional>

#include "../tests.h"

using namespace crater_tests;
using crater::analysis::CraterProfile;
using crater::analysis::measure_crater;

template <int dim>
using V = crater::sph::Vec<dim>;

// Lattice: the first axis over [x0, n), the second (3D) over [y0, n), the
// last over [-nz, 0); drop(x_initial) moves each top-layer particle down,
// lifted(x_initial) marks a particle damaged and raised by 2.
template <int dim>
crater::sph::ParticleStorage<dim>
surface(const int                                    x0,
        const int                                    y0,
        const int                                    n,
        const std::function<double(const V<dim> &)> &drop,
        const std::function<bool(const V<dim> &)>   &lifted = {})
{
  crater::sph::ParticleStorage<dim> p;
  const int                         nz = 4;
  const int                         ny = dim == 3 ? n - y0 : 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = x0; i < n; ++i)
        {
          V<dim> x;
          x[0] = i + 0.5;
          if (dim == 3)
            x[1] = y0 + j + 0.5;
          x[dim - 1] = -k - 0.5;
          p.add_particle(x, V<dim>::Zero(), 1.0, 1.0);
        }
  for (unsigned int i = 0; i < p.n_owned; ++i)
    {
      const V<dim> &x0i = p.x_initial[i];
      if (x0i[dim - 1] > -1)
        {
          p.x[i][dim - 1] -= drop(x0i);
          if (lifted && lifted(x0i))
            {
              p.damage[i] = 1;
              p.x[i][dim - 1] += 2 + drop(x0i);
            }
        }
    }
  return p;
}

void
expect_within(const std::string &what,
              const double       got,
              const double       want,
              const double       tolerance)
{
  check(what + " = " + num(want) + " +- " + num(tolerance),
        std::abs(got - want) <= tolerance,
        "measured " + num(got));
}

void
expect(const std::string &what, const double got, const double want)
{
  check(what + " = " + num(want),
        std::abs(got - want) <= 1e-12 * std::max(1.0, std::abs(want)),
        "measured " + num(got));
}

int
main()
{
  const double settle = 0.3;
  {
    const auto p = surface<3>(0, 0, 12, [&](const V<3> &) { return settle; });
    const CraterProfile c = measure_crater<3>(p, 1.0, 1.0, true);
    expect("flat settled surface: depth", c.depth, 0);
    expect("flat settled surface: width", c.width, 0);
    expect("flat settled surface: reference drop", c.reference_drop, settle);
  }

  // Spherical cap, quarter block (x, y >= 0), normal impact.
  const double d = 2.0, cap = 8.5;
  const auto   cap_drop = [&](const V<3> &x) {
    const double r2 = x[0] * x[0] + x[1] * x[1];
    return settle + (r2 < cap * cap ? d * (1 - r2 / (cap * cap)) : 0.0);
  };
  const double depth = d * (1 - 0.5 / (cap * cap)); // site (0.5, 0.5)
  // The drawn cap's radius at 5% of the depth, and the largest lattice
  // radius inside it.
  const double r_edge = cap * std::sqrt(1 - 0.05 * depth / d);
  double       r_sunk = 0;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      {
        const double r2 = (i + 0.5) * (i + 0.5) + (j + 0.5) * (j + 0.5);
        if (r2 < cap * cap && d * (1 - r2 / (cap * cap)) > 0.05 * depth)
          r_sunk = std::max(r_sunk, std::sqrt(r2));
      }
  double volume_without_rim = 0;
  {
    const auto          p = surface<3>(0, 0, 20, cap_drop);
    const CraterProfile c = measure_crater<3>(p, 1.0, 1.0, true);
    expect("spherical cap: depth", c.depth, depth);
    expect_within("spherical cap: width", c.width, 2 * r_edge, 0.6);
    expect_within("spherical cap: depression width",
                  c.depression_width,
                  2 * r_edge,
                  0.6);
    check("spherical cap: transverse width = width (normal impact)",
          c.transverse_width == c.width,
          "measured " + num(c.transverse_width));
    expect("spherical cap: reference drop", c.reference_drop, settle);
    expect("spherical cap: removed volume", c.removed_volume, 0);
    // The volume: every top site's drop beyond 5% of the depth (unit area),
    // and within 2% of the drawn quarter paraboloid's pi c^2 d / 8 (the
    // lattice's sum and the level's truncation: -0.17%).
    double sunk = 0;
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j)
        {
          const double h = cap_drop(V<3>(i + 0.5, j + 0.5, -0.5)) - settle;
          if (h > 0.05 * depth)
            sunk += h;
        }
    expect("spherical cap: volume (the sites' drops)", c.volume, sunk);
    expect_within("spherical cap: volume against pi c^2 d / 8",
                  c.volume / (M_PI * cap * cap * d / 8),
                  1.0,
                  0.02);
    volume_without_rim = c.volume;
  }
  {
    // A rim of removed material just outside the depression: lattice sites
    // with r_sunk < r < r_sunk + 1.2.
    double     r_rim = 0, n_rim = 0;
    const auto rim = [&](const V<3> &x) {
      const double r = std::hypot(x[0], x[1]);
      return r > r_sunk + 1e-9 && r < r_sunk + 1.2;
    };
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j)
        if (rim(V<3>(i + 0.5, j + 0.5, -0.5)))
          {
            r_rim = std::max(r_rim, std::hypot(i + 0.5, j + 0.5));
            ++n_rim;
          }
    const auto          p = surface<3>(0, 0, 20, cap_drop, rim);
    const CraterProfile c = measure_crater<3>(p, 1.0, 1.0, true);
    expect("cap with removed rim: depth", c.depth, depth);
    expect_within("cap with removed rim: width", c.width, 2 * r_rim, 1.0);
    expect_within("cap with removed rim: depression width",
                  c.depression_width,
                  2 * r_edge,
                  0.6);
    expect("cap with removed rim: removed volume", c.removed_volume, n_rim);
    expect("cap with removed rim: volume = the dent's + the removed",
           c.volume,
           volume_without_rim + n_rim);
    expect("cap with removed rim: damaged volume", c.damaged_volume, n_rim);
    expect("cap with removed rim: detached volume (lifted clear)",
           c.detached_volume,
           n_rim);
  }

  {
    auto p = surface<3>(0, 0, 20, cap_drop);
    for (unsigned int i = 0; i < p.n_owned; ++i)
      {
        const V<3> &x0i = p.x_initial[i];
        const bool  top = x0i[2] > -1;
        if (top && x0i[0] > 17 && x0i[0] < 19 && x0i[1] > 17 && x0i[1] < 19)
          p.x[i][2] += 3 + settle;
        if (top && x0i[0] == 10.5 && x0i[1] == 19.5)
          {
            p.x[i][2]   = -10.5;
            p.damage[i] = 1;
          }
        if (x0i[0] == 1.5 && x0i[1] == 0.5 && x0i[2] > -2)
          p.damage[i] = 1;
      }
    const CraterProfile c = measure_crater<3>(p, 1.0, 1.0, true);
    expect("cap with a fragment: depth", c.depth, depth);
    expect("cap with a fragment: detached volume", c.detached_volume, 5);
    expect("cap with a fragment: removed volume", c.removed_volume, 5);
    expect("cap with a fragment: damaged volume (the rubble and the stray)",
           c.damaged_volume,
           3);
    // The deepest failed particle that is attached: the rubble's top one
    // (site (1.5, 0.5), dropped with the cap), not the stray at 10.5.
    expect("cap with a fragment: damage depth (the rubble's, not the stray's)",
           c.damage_depth,
           0.5 + cap_drop(V<3>(1.5, 0.5, -0.5)));
    expect("cap with a fragment: volume = the dent's + the detached",
           c.volume,
           volume_without_rim + 5);
    expect_within("cap with a fragment: width", c.width, 2 * r_edge, 0.6);
  }

  // Elliptical dent centred at x = 3 on a half block (x in [-16, 16),
  // y >= 0), an oblique impact along x.
  {
    const double ax = 6.3, ay = 4.2, x0 = 3.0;
    const auto   q = [&](const V<3> &x) {
      return std::pow((x[0] - x0) / ax, 2) + std::pow(x[1] / ay, 2);
    };
    const auto dent = [&](const V<3> &x) {
      return settle + (q(x) < 1 ? d * (1 - q(x)) : 0.0);
    };
    double deepest = 0;
    for (int i = -16; i < 16; ++i)
      for (int j = 0; j < 16; ++j)
        deepest
          = std::max(deepest, dent(V<3>(i + 0.5, j + 0.5, -0.5)) - settle);
    // The profiles are the rows' deepest sites: along x the row y = 0.5,
    // across the row x = 3.5; where each drawn profile drops by 5%.
    const double level  = 1 - 0.05 * deepest / d;
    const double along  = 2 * ax * std::sqrt(level - std::pow(0.5 / ay, 2));
    const double across = ay * std::sqrt(level - std::pow((3.5 - x0) / ax, 2));
    const auto   p      = surface<3>(-16, 0, 16, dent);
    const CraterProfile c = measure_crater<3>(p, 1.0, 1.0, false);
    expect("oblique ellipse: depth", c.depth, deepest);
    expect_within("oblique ellipse: width along x", c.width, along, 0.6);
    expect_within("oblique ellipse: transverse width",
                  c.transverse_width,
                  2 * across,
                  0.6);
  }

  {
    const double ax = 6.3, ay = 4.2;
    const auto   q = [&](const V<3> &x) {
      return std::pow(x[0] / ax, 2) + std::pow(x[1] / ay, 2);
    };
    const auto dent = [&](const V<3> &x) {
      return settle + (q(x) < 1 ? d * (1 - q(x)) : 0.0);
    };
    const auto far = [](const V<3> &x) { return x[0] == 12.5 && x[1] == 12.5; };
    const auto p   = surface<3>(-16, -16, 16, dent, far);
    double     deepest = 0, sites = 0;
    for (int i = -16; i < 16; ++i)
      for (int j = -16; j < 16; ++j)
        deepest
          = std::max(deepest, dent(V<3>(i + 0.5, j + 0.5, -0.5)) - settle);
    for (int i = -16; i < 16; ++i)
      for (int j = -16; j < 16; ++j)
        if (dent(V<3>(i + 0.5, j + 0.5, -0.5)) - settle > 0.05 * deepest)
          ++sites;
    const double        level = 1 - 0.05 * deepest / d;
    const CraterProfile c     = measure_crater<3>(p, 1.0, 1.0, true);
    expect("ellipse on a whole block: footprint area = its sites",
           c.footprint_area,
           sites);
    expect_within("ellipse on a whole block: footprint area / pi a b level",
                  c.footprint_area / (M_PI * ax * ay * level),
                  1.0,
                  0.03);
    expect_within("ellipse on a whole block: footprint width = major axis",
                  c.footprint_width,
                  2 * ax * std::sqrt(level),
                  1.0);
    expect_within("ellipse on a whole block: footprint breadth = minor axis",
                  c.footprint_breadth,
                  2 * ay * std::sqrt(level),
                  1.0);
    expect("ellipse on a whole block: footprint inside the block",
           c.footprint_at_side,
           false);
  }

  // A groove along x through the whole block (an edge's cut): the footprint
  // reaches the block's side, its breadth is the rows deeper than the level
  // (cells one spacing each: exact), whatever the far field's share of it.
  {
    const double b      = 3.2;
    const auto   groove = [&](const V<3> &x) {
      return settle
             + (std::abs(x[1]) < b ? d * (1 - std::pow(x[1] / b, 2)) : 0.0);
    };
    const auto          p    = surface<3>(-16, -16, 16, groove);
    const CraterProfile c    = measure_crater<3>(p, 1.0, 1.0, true);
    double              rows = 0;
    for (int j = -16; j < 16; ++j)
      if (groove(V<3>(0.5, j + 0.5, -0.5)) - settle - c.reference_drop
          > 0.05 * c.depth)
        ++rows;
    expect("groove through the block: footprint at the block's side",
           c.footprint_at_side,
           true);
    expect("groove through the block: footprint breadth = its rows",
           c.footprint_breadth,
           rows);
  }

  // 2D half block x >= 0, parabolic dent.
  {
    const double c2   = 5.5;
    const auto   dent = [&](const V<2> &x) {
      return settle
             + (std::abs(x[0]) < c2 ? d * (1 - x[0] * x[0] / (c2 * c2)) : 0.0);
    };
    const double        depth2 = d * (1 - 0.25 / (c2 * c2));
    const double        r      = c2 * std::sqrt(1 - 0.05 * depth2 / d);
    const auto          p      = surface<2>(0, 0, 30, dent);
    const CraterProfile c      = measure_crater<2>(p, 1.0, 1.0, true);
    expect("2D parabola: depth", c.depth, depth2);
    expect_within("2D parabola: width", c.width, 2 * r, 0.6);
  }
  return finish();
}
