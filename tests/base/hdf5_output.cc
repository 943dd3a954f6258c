// Run/Output format = hdf5: particle frames as particles_NNNNN.h5 with the
// series particles.xdmf (XDMF 2, a temporal collection of vertex grids).
// - every grid of the .xdmf names a frame file that exists, and every array
//   it names is in that file with the rows and columns it states;
// - the frame at the last step (Output interval 0: the first and the last
//   step) holds the solver's state to the last bit
//   (doubles): positions, velocity, pressure, density, damage, id, against
//   the checkpoint written at the same step;
// - the stress tensor is the 3x3 Cauchy stress: its trace is -3p.
// For a 3D quarter impact and an axisymmetric one.

#include <crater/app/driver.h>
#include <crater/base/checkpoint.h>

#include <filesystem>
#include <fstream>
#include <hdf5.h>
#include <regex>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;
namespace fs = std::filesystem;

namespace
{
  /** Rows and columns of dataset @p name in @p file; {0, 0} if absent. */
  std::pair<hsize_t, hsize_t>
  shape(const std::string &file, const std::string &name)
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0)
      return {0, 0};
    std::pair<hsize_t, hsize_t> rc{0, 0};
    const hid_t                 d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
    if (d >= 0)
      {
        const hid_t s       = H5Dget_space(d);
        hsize_t     dims[2] = {0, 0};
        if (H5Sget_simple_extent_ndims(s) == 2)
          H5Sget_simple_extent_dims(s, dims, nullptr);
        rc = {dims[0], dims[1]};
        H5Sclose(s);
        H5Dclose(d);
      }
    H5Fclose(f);
    return rc;
  }

  std::vector<double>
  values(const std::string &file, const std::string &name)
  {
    const auto          rc = shape(file, name);
    std::vector<double> v(rc.first * rc.second);
    const hid_t         f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t         d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(d);
    H5Fclose(f);
    return v;
  }

  void
  check_run(const std::string &label, const std::vector<std::string> &set)
  {
    const std::string        dir = label;
    std::vector<std::string> args
      = {prm_file("quickstart.prm"), "--output", dir};
    for (const auto &s : set)
      {
        args.push_back("--set");
        args.push_back(s);
      }
    for (const char *s : {"Run/Output format=hdf5",
                          "Run/Maximum steps=60",
                          "Run/Checkpoint steps=60",
                          "Run/Output interval=0",
                          "Run/Progress interval=0"})
      {
        args.push_back("--set");
        args.push_back(s);
      }
    std::ostringstream out, err;
    const int          code = crater::run_application(args, out, err);
    std::cout << label << ": exit " << code << " " << err.str();
    check(label + ": run completes, particles.xdmf written",
          code == 0 && fs::exists(dir + "/particles.xdmf"));

    // Every grid's arrays: the file exists, the dataset has the stated
    // shape.
    std::ifstream      in(dir + "/particles.xdmf");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string xdmf = text.str();
    const std::regex  item(
      "<DataItem Dimensions=\"([0-9]+) ([0-9]+)\"[^>]*>([^:<]+):/([^<]+)<");
    unsigned int items = 0, good = 0;
    std::string  last;
    for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), item);
         it != std::sregex_iterator();
         ++it)
      {
        ++items;
        const auto rc = shape(dir + "/" + (*it)[3].str(), (*it)[4].str());
        good += rc.first == std::stoull((*it)[1].str())
                && rc.second == std::stoull((*it)[2].str());
        last = (*it)[3].str();
      }
    const std::regex time_tag("<Time ");
    const auto       grids
      = std::distance(std::sregex_iterator(xdmf.begin(), xdmf.end(), time_tag),
                      std::sregex_iterator());
    std::cout << label << ": " << grids << " frames, " << items << " arrays, "
              << good << " as stated\n";
    check(label + ": every array the .xdmf names exists with its shape",
          grids >= 2 && items > 0 && good == items);

    // The last frame against the state in the checkpoint of that step.
    using crater::Checkpoint;
    const Checkpoint          c(dir + "/checkpoint.h5", Checkpoint::Mode::read);
    const std::string         frame = dir + "/" + last;
    std::vector<double>       x, v, p, rho, damage;
    std::vector<unsigned int> id;
    c.get("particles/x", x);
    c.get("particles/v", v);
    c.get("particles/p", p);
    c.get("particles/rho", rho);
    c.get("particles/damage", damage);
    c.get("particles/id", id);
    const unsigned int n   = c.get_integer("particles/n_owned");
    const unsigned int dim = x.size() / p.size();
    const auto         X
      = values(frame, "coordinates_m"),
      V = values(frame, "velocity_m_per_s"), P = values(frame, "pressure_Pa"),
      R = values(frame, "density_kg_per_m3"), D = values(frame, "damage"),
      I = values(frame, "id"), S = values(frame, "stress_Pa");
    bool   same  = X.size() == 3 * std::size_t(n) && P.size() == n;
    double trace = 0, scale = 0;
    for (unsigned int i = 0; same && i < n; ++i)
      {
        for (unsigned int d = 0; d < 3; ++d)
          same = same && X[3 * i + d] == (d < dim ? x[dim * i + d] : 0.0)
                 && V[3 * i + d] == (d < dim ? v[dim * i + d] : 0.0);
        same = same && P[i] == p[i] && R[i] == rho[i] && D[i] == damage[i]
               && I[i] == id[i];
        trace = std::max(trace,
                         std::abs(S[9 * i] + S[9 * i + 4] + S[9 * i + 8]
                                  + 3 * p[i]));
        scale = std::max(scale, std::abs(p[i]));
      }
    check(label + ": the last frame is the solver's state to the last bit",
          same);
    check(label + ": stress trace is -3p (to round-off)",
          trace <= 1e-12 * scale,
          num(trace) + " Pa against |p| up to " + num(scale));
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  check_run("quarter_3d", {"Impactor/Type=rigid"});
  check_run("axisymmetric",
            {"Run/Geometry=axisymmetric",
             "Impact/Particles per contact radius=4"});
  return finish();
}
