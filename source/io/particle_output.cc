#include <crater/base/hdf5_image.h>
#include <crater/base/output_files.h>
#include <crater/io/particle_output.h>

#include <deal.II/base/data_out_base.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <hdf5.h>
#include <iomanip>
#ifdef __GLIBC__
#  include <malloc.h>
#endif
#include <stdexcept>
#include <tuple>
#include <type_traits>

namespace crater
{
  namespace io
  {
    template <int dim>
    ParticleOutput<dim>::ParticleOutput(const std::string      &directory,
                                        const std::string      &base,
                                        const bool              hdf5,
                                        const sph::Domain<dim> *ranks)
      : directory(directory)
      , base(base)
      , hdf5(hdf5)
      , ranks(ranks)
    {}



    template <int dim>
    bool
    ParticleOutput<dim>::parallel() const
    {
#ifdef H5_HAVE_PARALLEL
      return hdf5 && ranks && ranks->n_ranks() > 1;
#else
      return false; // a serial HDF5: rank 0 writes the gathered glass
#endif
    }



    template <int dim>
    std::string
    ParticleOutput<dim>::pvd_file() const
    {
      return directory + "/" + base + (hdf5 ? ".xdmf" : ".pvd");
    }



    namespace
    {
      /** One output field: name, components (1, a vector's dim or a
       * tensor's dim^2, or 3 and 9 for XDMF), values row by row. */
      struct Column
      {
        std::string         name;
        unsigned int        components = 1;
        std::vector<double> values;
      };

      /**
       * The fields of every owned particle: velocity (vector), Cauchy stress
       * (tensor), then scalars. @p padded: vectors with 3 and tensors with 9
       * components (XDMF's Vector and Tensor), the plane-strain zz stress
       * inside the tensor; otherwise dim and dim^2 with stress_zz_Pa apart
       * (the VTU's layout).
       */
      template <int dim>
      std::vector<Column>
      particle_columns(const sph::ParticleStorage<dim> &P, const bool padded)
      {
        const unsigned int  n  = P.n_owned;
        const unsigned int  nv = padded ? 3 : dim, nt = padded ? 3 : dim;
        std::vector<Column> c;
        c.push_back({"velocity_m_per_s", nv, {}});
        c.push_back({"stress_Pa", nt * nt, {}});
        if (dim == 2 && !padded)
          c.push_back({"stress_zz_Pa", 1, {}});
        for (const char *scalar : {"von_mises_stress_Pa",
                                   "pressure_Pa",
                                   "density_kg_per_m3",
                                   "internal_energy_J_per_kg",
                                   "damage",
                                   "tensile_damage",
                                   "plastic_strain",
                                   "bulking_pressure_Pa",
                                   "fixed",
                                   "id",
                                   "body"})
          c.push_back({scalar, 1, {}});
        for (auto &column : c)
          column.values.reserve(std::size_t(n) * column.components);
        for (unsigned int i = 0; i < n; ++i)
          {
            unsigned int k = 0;
            for (unsigned int d = 0; d < nv; ++d)
              c[k].values.push_back(d < dim ? P.v[i][d] : 0.0);
            ++k;
            // Full 3x3 deviator (plane strain: S_zz = -(S_xx + S_yy)).
            Eigen::Matrix3d S                    = Eigen::Matrix3d::Zero();
            S.template topLeftCorner<dim, dim>() = P.S[i];
            if (dim == 2)
              S(2, 2) = -(S(0, 0) + S(1, 1));
            for (unsigned int a = 0; a < nt; ++a)
              for (unsigned int b = 0; b < nt; ++b)
                c[k].values.push_back(S(a, b) - (a == b ? P.p[i] : 0.0));
            ++k;
            if (dim == 2 && !padded)
              c[k++].values.push_back(S(2, 2) - P.p[i]);
            for (const double v :
                 {std::sqrt(1.5 * S.squaredNorm()), // sqrt(3 J2)
                  P.p[i],
                  P.rho[i],
                  P.e[i],
                  P.damage[i],
                  P.tensile_damage[i],
                  P.plastic_strain[i],
                  P.bulking_pressure[i],
                  double(P.fixed[i]),
                  double(P.id[i]),
                  double(P.body[i])})
              c[k++].values.push_back(v);
          }
        return c;
      }

      /**
       * A 2D dataset @p total x components into @p file (HDF5; double or
       * unsigned int), of which this process writes the @p rows from row
       * @p first (all of them on one process; on several, every rank calls
       * it with its block and @p transfer a collective transfer list).
       */
      template <typename T>
      bool
      write_hdf5_dataset(const hid_t        file,
                         const std::string &name,
                         const T           *data,
                         const std::size_t  rows,
                         const unsigned int components,
                         const std::size_t  first    = 0,
                         const std::size_t  total    = 0,
                         const hid_t        transfer = H5P_DEFAULT)
      {
        const hid_t type
          = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_UINT;
        const hsize_t dims[2]  = {total > 0 ? total : rows, components};
        const hsize_t start[2] = {first, 0}, count[2] = {rows, components};
        const hid_t   space  = H5Screate_simple(2, dims, nullptr);
        const hid_t   memory = H5Screate_simple(2, count, nullptr);
        const hid_t   set    = H5Dcreate2(file,
                                     name.c_str(),
                                     type,
                                     space,
                                     H5P_DEFAULT,
                                     H5P_DEFAULT,
                                     H5P_DEFAULT);
        bool          ok     = set >= 0;
        if (rows > 0)
          H5Sselect_hyperslab(
            space, H5S_SELECT_SET, start, nullptr, count, nullptr);
        else
          {
            H5Sselect_none(space);
            H5Sselect_none(memory);
          }
        // Every rank writes, even an empty block, when the transfer is
        // collective.
        if (ok && (rows > 0 || transfer != H5P_DEFAULT))
          ok = H5Dwrite(set, type, memory, space, transfer, data) >= 0;
        if (set >= 0)
          H5Dclose(set);
        H5Sclose(memory);
        H5Sclose(space);
        return ok;
      }
    } // namespace



    template <int dim>
    void
    ParticleOutput<dim>::write(const sph::ParticleStorage<dim> &P,
                               const double                     time)
    {
      char name[64];
      std::snprintf(name,
                    sizeof(name),
                    "%s_%05u.%s",
                    base.c_str(),
                    static_cast<unsigned int>(frames.size()),
                    hdf5 ? "h5" : "vtu");
      const std::string file = directory + "/" + name;
      if (hdf5)
        write_hdf5_frame(P, file);
      else
        write_vtu_frame(P, time, file);
#ifdef __GLIBC__
      // A frame's copies of the fields (for VTU about 0.8 KB a particle in
      // 3D) are freed now, but the heap would keep their pages: give them
      // back, so a long run's resident memory is that of its state.
      malloc_trim(0);
#endif
      frames.emplace_back(time, name);
      if (!parallel() || ranks->is_root())
        write_series();
    }



    template <int dim>
    void
    ParticleOutput<dim>::write_vtu_frame(const sph::ParticleStorage<dim> &P,
                                         const double                     time,
                                         const std::string &file) const
    {
      namespace DOB = dealii::DataOutBase;
      using DCI
        = dealii::DataComponentInterpretation::DataComponentInterpretation;
      const unsigned int  n       = P.n_owned;
      std::vector<Column> columns = particle_columns(P, false);
      // deal.II stores every field as Float32 (the id is exact up to 2^24
      // particles).
      std::vector<std::string> names;
      std::vector<std::tuple<unsigned int, unsigned int, std::string, DCI>>
        ranges;
      for (const auto &column : columns)
        {
          if (column.components > 1)
            ranges.emplace_back(names.size(),
                                names.size() + column.components - 1,
                                column.name,
                                column.components == dim ?
                                  dealii::DataComponentInterpretation::
                                    component_is_part_of_vector :
                                  dealii::DataComponentInterpretation::
                                    component_is_part_of_tensor);
          names.insert(names.end(), column.components, column.name);
        }
      std::vector<DOB::Patch<0, dim>> patches(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          auto &patch = patches[i];
          for (int d = 0; d < dim; ++d)
            patch.vertices[0][d] = P.x[i][d];
          patch.patch_index = i;
          patch.data.reinit(names.size(), 1);
          unsigned int c = 0;
          for (const auto &column : columns)
            for (unsigned int k = 0; k < column.components; ++k)
              patch.data(c++, 0) = column.values[i * column.components + k];
        }
      // The patches hold the values now: the columns go before the writer
      // makes its own copies.
      for (auto &column : columns)
        std::vector<double>().swap(column.values);
      DOB::VtkFlags flags;
      flags.time                = time;
      flags.print_date_and_time = false;
      flags.compression_level   = DOB::VtkFlags::best_speed;
      write_file(file, [&](std::ostream &out) {
        DOB::write_vtu(patches, names, ranges, flags, out);
      });
    }



    template <int dim>
    void
    ParticleOutput<dim>::write_hdf5_frame(const sph::ParticleStorage<dim> &P,
                                          const std::string               &file)
    {
      // On several ranks each writes its owned particles as one block of
      // rows (rank after rank: the order of the rows is the ranks', the id
      // column names each particle) through MPI-IO into one file.
      const bool         together = parallel();
      const unsigned int n        = P.n_owned;
      const std::size_t  first    = together ? ranks->offset() : 0;
      const std::size_t  total    = together ? ranks->n_global() : n;
      n_points                    = total;
      std::vector<double> xyz(3 * std::size_t(n), 0.0);
      for (unsigned int i = 0; i < n; ++i)
        for (int d = 0; d < dim; ++d)
          xyz[3 * i + d] = P.x[i][d];
      const std::string part = file + ".part";
      // One process: the file is built in memory and crater writes it
      // (base/hdf5_image.h: HDF5 must not meet a full disk in H5Fclose).
      // Several ranks write through MPI-IO; a failure there ends them all
      // (MPI_Abort), so the library's shutdown is not reached.
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      hid_t access = -1, transfer = H5P_DEFAULT, h5 = -1;
      if (together)
        {
#ifdef H5_HAVE_PARALLEL
          access   = H5Pcreate(H5P_FILE_ACCESS);
          transfer = H5Pcreate(H5P_DATASET_XFER);
          H5Pset_fapl_mpio(access, ranks->communicator(), MPI_INFO_NULL);
          H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE);
          h5 = H5Fcreate(part.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
#endif
        }
      else
        h5 = create_hdf5_image();
      std::vector<unsigned int> cells(n);
      for (unsigned int i = 0; i < n; ++i)
        cells[i] = static_cast<unsigned int>(first + i);
      const auto write = [&](const std::string &name,
                             const auto        *data,
                             const unsigned int components) {
        return write_hdf5_dataset(
          h5, name, data, n, components, first, total, transfer);
      };
      // Every call made on every rank, failed or not: they are collective.
      bool ok = h5 >= 0;
      try
        {
          ok = write("coordinates_m", xyz.data(), 3) && ok;
          ok = write("cells", cells.data(), 1) && ok;
          for (const auto &column : particle_columns(P, true))
            ok = write(column.name, column.values.data(), column.components)
                 && ok;
        }
      catch (...)
        {
          // The columns' copies did not fit: close the file before going.
          if (h5 >= 0)
            H5Fclose(h5);
          if (access >= 0)
            H5Pclose(access);
          if (transfer != H5P_DEFAULT)
            H5Pclose(transfer);
          throw;
        }
      if (!together)
        {
          if (!ok)
            {
              if (h5 >= 0)
                H5Fclose(h5);
              throw OutputError("writing '" + file
                                + "' failed: HDF5 could not build it in "
                                  "memory");
            }
          write_hdf5_image(h5, file, false);
          return;
        }
      if (h5 >= 0)
        ok = H5Fclose(h5) >= 0 && ok;
      if (access >= 0)
        H5Pclose(access);
      if (transfer != H5P_DEFAULT)
        H5Pclose(transfer);
      ok = !ranks->any(!ok);
      if (!ok)
        {
          if (ranks->is_root())
            std::remove(part.c_str());
          throw OutputError("writing '" + part
                            + "' failed: " + system_reason());
        }
      if (ranks->is_root())
        commit_part_file(file);
    }



    template <int dim>
    void
    ParticleOutput<dim>::write_series() const
    {
      if (!hdf5)
        {
          write_file(pvd_file(), [&](std::ostream &out) {
            dealii::DataOutBase::write_pvd_record(out, frames);
          });
          return;
        }
      // XDMF 3: one grid of vertices per frame in a temporal collection, its
      // arrays in the frame's HDF5 file (ParaView's XDMF readers).
      sph::ParticleStorage<dim> none;
      const auto                columns = particle_columns(none, true);
      write_file(pvd_file(), [&](std::ostream &out) {
        out << "<?xml version=\"1.0\" ?>\n"
            << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
            << "<Xdmf Version=\"3.0\">\n  <Domain>\n"
            << "    <Grid Name=\"" << base
            << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
        out << std::setprecision(12);
        for (const auto &[t, f] : frames)
          {
            out << "      <Grid Name=\"" << f << "\" GridType=\"Uniform\">\n"
                << "        <Time Value=\"" << t << "\"/>\n"
                << "        <Topology TopologyType=\"Polyvertex\" "
                   "NumberOfElements=\""
                << n_points << "\" NodesPerElement=\"1\">\n"
                << "          <DataItem Dimensions=\"" << n_points
                << " 1\" NumberType=\"UInt\" Precision=\"4\" "
                   "Format=\"HDF\">"
                << f << ":/cells</DataItem>\n"
                << "        </Topology>\n"
                << "        <Geometry GeometryType=\"XYZ\">\n"
                << "          <DataItem Dimensions=\"" << n_points
                << " 3\" NumberType=\"Float\" Precision=\"8\" "
                   "Format=\"HDF\">"
                << f << ":/coordinates_m</DataItem>\n"
                << "        </Geometry>\n";
            for (const auto &column : columns)
              out << "        <Attribute Name=\"" << column.name
                  << "\" AttributeType=\""
                  << (column.components == 1 ? "Scalar" :
                      column.components == 3 ? "Vector" :
                                               "Tensor")
                  << "\" Center=\"Node\">\n"
                  << "          <DataItem Dimensions=\"" << n_points << " "
                  << column.components
                  << "\" NumberType=\"Float\" Precision=\"8\" "
                     "Format=\"HDF\">"
                  << f << ":/" << column.name << "</DataItem>\n"
                  << "        </Attribute>\n";
            out << "      </Grid>\n";
          }
        out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
      });
    }



    template class ParticleOutput<2>;
    template class ParticleOutput<3>;
  } // namespace io
} // namespace crater
