// The stream scene (Run/Scene = stream), coarse, in plane strain: a rigid
// 12.8 um alumina cylinder at 50 m/s, normal, on K9 glass (the paper's
// plane-strain case at 5 particles per contact radius, absorbing faces).
// - One impact at the centre, without settling, is the impact scene's run
//   to the last bit: crater depth, peak force, energy loss, rebound, steps.
// - Two impacts at the same point: the crater after both is deeper than
//   after one (measured +7.6%).
// - Across the impactor's replacement the system's energy balance closes
//   within 1e-3 (measured 5e-5 rigid, 7e-5 deformable) and its momentum
//   to round-off (2e-13; asserted 1e-10): the coupled step carries the
//   references over.
// - The draws: the same seed gives the same stream, another seed another;
//   4000 uniform aims lie in the square and average to its centre within
//   4 standard errors; normal speeds have the stated mean (4 standard
//   errors) and standard deviation (5%); folded angles lie in [5, 90] deg;
//   aim points are used in turn; log-normal diameters have the stated
//   median (4 standard errors) and geometric deviation (5%) and leave the
//   other draws unchanged.
// - An active zone of 2 contact radii on the JH-2 glass: the run stops
//   when the contact reaches its edge, naming the entry.
// - Two impacts 16 contact radii apart with zones of 8 a (JH-2): the
//   second's energy to the glass, rebound, peak force and removed volume
//   equal one impact's at its point within 2% (measured 0.3-0.7%); the
//   same stream on 1 thread writes the same impacts.csv; removal keeps
//   every particle and the glass's mass.
// - Removed glass carried off (Stream/Carry off removed glass, JH-2): the
//   first impact equals the one without it; the second steps exactly the
//   glass the first did not remove; energy within 1e-3, momentum to
//   1e-10.
// - Impactors of two drawn diameters (deformable, each built anew): energy
//   and momentum balances as above, the abrasive mass the two discs'
//   rho pi d^2 / 4 within 1e-3 (measured 4e-5).

#include <crater/app/driver.h>
#include <crater/scene/stream.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

namespace
{
  crater::Summary
  run(const std::string                               &dir,
      std::vector<std::pair<std::string, std::string>> overrides)
  {
    std::vector<std::pair<std::string, std::string>> all
      = {{"Run/Output directory", dir},
         {"Run/Output interval", "0"},
         {"Material/Model", "K9"},
         {"Impactor/Type", "rigid"},
         {"Impact/Particles per contact radius", "5"},
         {"Impact/Symmetry", "false"}};
    all.insert(all.end(), overrides.begin(), overrides.end());
    std::ostringstream log;
    return crater::run_file(
      prm_file("cao2021/impact_12.8um_50ms_90deg_plane_strain.prm"),
      all,
      log,
      {true});
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  using crater::scene::ImpactDraw;

  const auto one_impact = run("impact", {});
  const auto one_stream = run("stream_one",
                              {{"Run/Scene", "stream"},
                               {"Stream/Number of impacts", "1"},
                               {"Stream/Settling time limit", "0"}});
  for (const std::string key : {"crater_depth_m",
                                "max_contact_force_N",
                                "energy_loss_J",
                                "rebound_speed_m_per_s",
                                "n_steps",
                                "energy_error_relative"})
    check("one impact of a stream = the impact scene: " + key,
          one_stream.number(key) == one_impact.number(key),
          num(one_stream.number(key)) + " vs " + num(one_impact.number(key)));

  const auto twice = run("stream_twice",
                         {{"Run/Scene", "stream"},
                          {"Stream/Number of impacts", "2"},
                          {"Stream/Target", "points"},
                          {"Stream/Aim points", "0"}});
  check("two impacts at one point: deeper than one",
        twice.number("crater_depth_m") > one_impact.number("crater_depth_m"),
        num(twice.number("crater_depth_m")) + " vs "
          + num(one_impact.number("crater_depth_m")));
  check("two impacts: both recorded", twice.number("stream_impacts") == 2);
  check("two impacts: energy balance within 1e-3",
        std::abs(twice.number("energy_error_relative")) < 1e-3,
        num(twice.number("energy_error_relative")));
  check("two impacts: momentum of glass and impactors kept to 1e-10",
        twice.number("system_momentum_change_relative") < 1e-10,
        num(twice.number("system_momentum_change_relative")));
  // Deformable, of drawn diameters: each impact's body is built anew.
  const auto deformable = run("stream_deformable",
                              {{"Run/Scene", "stream"},
                               {"Impactor/Type", "deformable"},
                               {"Stream/Number of impacts", "2"},
                               {"Stream/Seed", "3"},
                               {"Stream/Diameter distribution", "uniform"},
                               {"Stream/Diameter spread", "3e-6"}});
  check("two impacts, deformable impactors of two diameters: energy balance "
        "within 1e-3",
        std::abs(deformable.number("energy_error_relative")) < 1e-3,
        num(deformable.number("energy_error_relative")));
  check("two impacts, deformable impactors of two diameters: momentum kept "
        "to 1e-10",
        deformable.number("system_momentum_change_relative") < 1e-10,
        num(deformable.number("system_momentum_change_relative")));
  {
    // The abrasive mass: the two discs' rho pi d^2 / 4 per metre (the
    // diameters from the seed alone; the mesh's mapped area within 1e-3).
    crater::scene::StreamParameters sd;
    sd.n_impacts       = 2;
    sd.seed            = 3;
    sd.diameter_law    = "uniform";
    sd.diameter_spread = 3e-6;
    const auto   dd = crater::scene::draw_impacts(sd, 50, 90, 12.8e-6, 1, 0, 2);
    const double discs
      = 3950 * M_PI / 4
        * (std::pow(dd[0].diameter, 2) + std::pow(dd[1].diameter, 2));
    check("two diameters drawn apart",
          std::abs(dd[0].diameter - dd[1].diameter) > 1e-7,
          num(dd[0].diameter) + ", " + num(dd[1].diameter));
    check_relative("abrasive mass of two drawn diameters",
                   deformable.number("stream_abrasive_mass_kg"),
                   discs,
                   1e-3);
  }
  {
    // An active zone of 2 contact radii on the paper's JH-2 glass, whose
    // comminuted contact grows past 2 Hertz radii: the run stops when the
    // contact reaches the zone's edge, naming the entry.
    std::string message;
    try
      {
        run("stream_zone_edge",
            {{"Run/Scene", "stream"},
             {"Material/Model", "JH-2"},
             {"Impact/Automatic size", "16"},
             {"Stream/Number of impacts", "1"},
             {"Stream/Active zone size", "2"}});
      }
    catch (const crater::RunFailed &e)
      {
        message = e.what();
      }
    check("a contact that outgrows the active zone stops the run, naming "
          "Stream/Active zone size",
          message.find("active zone's edge") != std::string::npos
            && message.find("Stream/Active zone size") != std::string::npos,
          message);
  }
  {
    // Two impacts 16 contact radii apart, beyond each other's active zone
    // of 8 a, on the paper's JH-2 glass, against one impact at the
    // second's point on the same block: the second impact's figures equal
    // the single impact's within 2% (the 3D patch: doc/stream.md). Its
    // depth is a few nm, below the coarse spacing of 274 nm, so it is not
    // compared.
    const std::vector<std::pair<std::string, std::string>> far
      = {{"Run/Scene", "stream"},
         {"Material/Model", "JH-2"},
         {"Impact/Automatic size", "24"},
         {"Impact/Boundary", "absorbing"},
         {"Stream/Target", "points"},
         {"Stream/Active zone size", "8"},
         {"Run/Threads", "2"}};
    const auto with = [&](std::vector<std::pair<std::string, std::string>> o) {
      o.insert(o.begin(), far.begin(), far.end());
      return o;
    };
    const auto far_two = run("stream_far",
                             with({{"Stream/Number of impacts", "2"},
                                   {"Stream/Aim points", "-11e-6; 11e-6"}}));
    const auto far_one = run("stream_far_single",
                             with({{"Stream/Number of impacts", "1"},
                                   {"Stream/Aim points", "11e-6"}}));
    // Every particle accounted for: removal takes none away, and the
    // glass's mass (block and fragments) is the block's as built.
    check("a stream that removes glass keeps its particles and mass: count "
          "equal, mass to 1e-12, removed volume > 0",
          far_two.number("glass_particles") == far_one.number("glass_particles")
            && std::abs(far_two.number("glass_mass_kg")
                        - far_one.number("glass_mass_kg"))
                 <= 1e-12 * far_one.number("glass_mass_kg")
            && far_two.number("stream_removed_volume_m3")
                 > far_one.number("stream_removed_volume_m3")
            && far_one.number("stream_removed_volume_m3") > 0,
          num(far_two.number("glass_mass_kg")) + " vs "
            + num(far_one.number("glass_mass_kg")));
    const auto two    = csv_columns("stream_far/impacts.csv"),
               single = csv_columns("stream_far_single/impacts.csv");
    for (const std::string key : {"energy_to_glass_J",
                                  "rebound_speed_m_per_s",
                                  "max_contact_force_N",
                                  "removed_volume_m3"})
      check_relative("two impacts 16 a apart, the second against one alone: "
                       + key,
                     two.at(key).at(1),
                     single.at(key).at(0),
                     2e-2);
    // The same stream on one thread (the runs above: two): impacts.csv to
    // the byte.
    run("stream_far_one_thread",
        with({{"Stream/Number of impacts", "2"},
              {"Stream/Aim points", "-11e-6; 11e-6"},
              {"Run/Threads", "1"}}));
    const auto bytes = [](const std::string &file) {
      std::ifstream      in(file);
      std::ostringstream all;
      all << in.rdbuf();
      return all.str();
    };
    check("a stream on 1 and on 2 threads: impacts.csv identical",
          bytes("stream_far/impacts.csv")
              == bytes("stream_far_one_thread/impacts.csv")
            && !bytes("stream_far/impacts.csv").empty());
  }
  {
    // Carrying removed glass off (the paper's JH-2 glass, 3 particles per
    // contact radius, which each impact breaks): the first impact, before
    // any glass left, is the same as without; the second steps exactly
    // the glass the first did not remove (impacts.csv's active particles:
    // in plane strain a particle's m / rho0 is dx^2); the balances stay
    // closed.
    const std::vector<std::pair<std::string, std::string>> broken
      = {{"Run/Scene", "stream"},
         {"Material/Model", "JH-2"},
         {"Impact/Particles per contact radius", "3"},
         {"Impact/Automatic size", "8"},
         {"Impact/Boundary", "absorbing"},
         {"Stream/Number of impacts", "1"},
         {"Stream/Target size", "2e-6"}};
    auto carry = broken;
    carry.emplace_back("Stream/Number of impacts", "2");
    carry.emplace_back("Stream/Carry off removed glass", "true");
    const auto kept   = run("stream_debris_kept", broken);
    const auto gone   = run("stream_debris_carried_off", carry);
    const auto rows   = csv_columns("stream_debris_carried_off/impacts.csv"),
               first  = csv_columns("stream_debris_kept/impacts.csv");
    const double dx   = gone.number("particle_spacing_m");
    const double n    = gone.number("glass_particles");
    bool         same = !first.empty() && rows.at("impact").size() == 2;
    for (const auto &[column, values] : first)
      same = same && values.at(0) == rows.at(column).at(0);
    check("carrying removed glass off: the first impact (before any glass "
          "left) as without it",
          same);
    const double removed = rows.at("removed_volume_m3").at(0);
    check("carrying removed glass off: the second impact steps the glass "
          "the first did not remove, exactly",
          removed > 0 && rows.at("active_particles").at(0) == n
            && std::abs(rows.at("active_particles").at(1)
                        - (n - removed / (dx * dx)))
                 < 1e-6,
          num(rows.at("active_particles").at(1)) + " of " + num(n)
            + ", removed " + num(removed / (dx * dx)));
    // The solver's own count (its zone list) against the scene's.
    check("carrying removed glass off: the solver steps the particles the "
          "scene counts",
          gone.has("stepping_particles")
            && gone.number("stepping_particles")
                 == rows.at("active_particles").at(1),
          gone.has("stepping_particles") ?
            num(gone.number("stepping_particles")) :
            std::string("no stepping_particles"));
    check("carrying removed glass off: energy balance within 1e-3, momentum "
          "to 1e-10",
          std::abs(gone.number("energy_error_relative")) < 1e-3
            && gone.number("system_momentum_change_relative") < 1e-10,
          num(gone.number("energy_error_relative")) + ", "
            + num(gone.number("system_momentum_change_relative")));
    std::cout << "carried off: " << rows.at("active_particles").at(1) << " of "
              << n << " particles step in the second impact; "
              << kept.number("n_steps") << " steps in the first" << std::endl;
  }
  std::cout << "one impact: depth " << one_impact.number("crater_depth_m")
            << " m; two at one point: " << twice.number("crater_depth_m")
            << " m; energy error " << twice.number("energy_error_relative")
            << ", momentum " << twice.number("system_momentum_change_relative")
            << std::endl;

  // The draws.
  crater::scene::StreamParameters s;
  s.n_impacts    = 4000;
  s.seed         = 7;
  s.target       = "uniform";
  s.target_size  = 2e-6;
  s.speed_law    = "normal";
  s.speed_spread = 5;
  s.angle_law    = "normal";
  s.angle_spread = 10;
  const auto a
    = crater::scene::draw_impacts(s, 50, 85, 12.8e-6, 10e-6, 1e-6, 3);
  const auto b
    = crater::scene::draw_impacts(s, 50, 85, 12.8e-6, 10e-6, 1e-6, 3);
  bool same = a.size() == b.size();
  for (unsigned int k = 0; same && k < a.size(); ++k)
    same = a[k].x == b[k].x && a[k].y == b[k].y && a[k].speed == b[k].speed
           && a[k].angle == b[k].angle && a[k].azimuth == b[k].azimuth;
  check("draws: the same seed gives the same stream", same);
  s.seed = 8;
  const auto c
    = crater::scene::draw_impacts(s, 50, 85, 12.8e-6, 10e-6, 1e-6, 3);
  check("draws: another seed another stream", c[0].x != a[0].x);
  double mx = 0, my = 0, ms = 0, ss = 0;
  bool   inside = true, angles = true;
  for (const ImpactDraw &d : a)
    {
      inside = inside && std::abs(d.x) <= 2e-6 && std::abs(d.y) <= 2e-6;
      angles = angles && d.angle >= 5 && d.angle <= 90 && d.azimuth >= 0
               && d.azimuth < 360;
      mx += d.x / a.size();
      my += d.y / a.size();
      ms += d.speed / a.size();
    }
  for (const ImpactDraw &d : a)
    ss += std::pow(d.speed - ms, 2) / (a.size() - 1);
  const double se_aim = 2e-6 / std::sqrt(3.0 * a.size());
  check("draws: uniform aims inside the square", inside);
  check("draws: uniform aims average to the centre within 4 standard errors",
        std::abs(mx) < 4 * se_aim && std::abs(my) < 4 * se_aim,
        num(mx) + ", " + num(my) + " against " + num(se_aim));
  check("draws: normal speed's mean within 4 standard errors",
        std::abs(ms - 50) < 4 * 5 / std::sqrt(double(a.size())),
        num(ms));
  check_relative("draws: normal speed's standard deviation",
                 std::sqrt(ss),
                 5,
                 0.05);
  check("draws: folded angles in [5, 90] deg, azimuths in [0, 360)", angles);
  // Log-normal diameters (median 12.8 um, sigma_g 1.2; the redraw outside
  // half to twice the median cuts 1e-4 of them): ln d has mean ln d50
  // (4 standard errors) and standard deviation ln sigma_g (5%); the other
  // draws are those of the fixed diameter.
  s.diameter_law       = "lognormal";
  s.diameter_deviation = 1.2;
  const auto ln
    = crater::scene::draw_impacts(s, 50, 85, 12.8e-6, 10e-6, 1e-6, 3);
  double ml = 0, sl = 0;
  bool   others = true, bounded = true, fixed_d = true;
  for (unsigned int k = 0; k < ln.size(); ++k)
    {
      ml += std::log(ln[k].diameter / 12.8e-6) / ln.size();
      others = others && ln[k].x == c[k].x && ln[k].speed == c[k].speed
               && ln[k].angle == c[k].angle && ln[k].azimuth == c[k].azimuth;
      bounded
        = bounded && ln[k].diameter >= 6.4e-6 && ln[k].diameter <= 25.6e-6;
      fixed_d = fixed_d && c[k].diameter == 12.8e-6;
    }
  for (const ImpactDraw &d : ln)
    sl += std::pow(std::log(d.diameter / 12.8e-6) - ml, 2) / (ln.size() - 1);
  check("draws: a fixed diameter is Impactor/Diameter", fixed_d);
  check("draws: the diameter's law leaves the other draws as they were",
        others);
  check("draws: log-normal diameters within half to twice the median", bounded);
  check("draws: log-normal ln(d/d50) has mean 0 within 4 standard errors",
        std::abs(ml) < 4 * std::log(1.2) / std::sqrt(double(ln.size())),
        num(ml));
  check_relative("draws: log-normal geometric standard deviation",
                 std::exp(std::sqrt(sl)),
                 1.2,
                 0.05);
  s.target    = "points";
  s.points    = "1e-6, 2e-6; -3e-6, 0";
  s.n_impacts = 3;
  const auto p
    = crater::scene::draw_impacts(s, 50, 90, 12.8e-6, 10e-6, 1e-6, 3);
  check("draws: aim points in turn",
        p[0].x == 1e-6 && p[0].y == 2e-6 && p[1].x == -3e-6 && p[1].y == 0
          && p[2].x == 1e-6);
  return finish();
}
