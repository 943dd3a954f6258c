#include <crater/base/checkpoint.h>
#include <crater/base/hdf5_image.h>
#include <crater/base/input.h>
#include <crater/base/output_files.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <hdf5.h>

namespace crater
{
  namespace
  {
    template <typename T>
    hid_t
    native_type();
    template <>
    hid_t
    native_type<double>()
    {
      return H5T_NATIVE_DOUBLE;
    }
    template <>
    hid_t
    native_type<unsigned int>()
    {
      return H5T_NATIVE_UINT;
    }
    template <>
    hid_t
    native_type<int>()
    {
      return H5T_NATIVE_INT;
    }
    template <>
    hid_t
    native_type<std::uint8_t>()
    {
      return H5T_NATIVE_UINT8;
    }
    template <>
    hid_t
    native_type<long long>()
    {
      return H5T_NATIVE_LLONG;
    }
  } // namespace

  struct Checkpoint::Impl
  {
    hid_t file = -1;

    template <typename T>
    void
    write(const std::string &path,
          const std::string &name,
          const T           *data,
          std::size_t        n)
    {
      const hsize_t dims[1] = {static_cast<hsize_t>(n)};
      const hid_t   space   = H5Screate_simple(1, dims, nullptr);
      const hid_t   links   = H5Pcreate(H5P_LINK_CREATE);
      H5Pset_create_intermediate_group(links, 1);
      const hid_t set    = H5Dcreate2(file,
                                   name.c_str(),
                                   native_type<T>(),
                                   space,
                                   links,
                                   H5P_DEFAULT,
                                   H5P_DEFAULT);
      herr_t      status = set < 0 ? -1 : 0;
      if (set >= 0 && n > 0)
        status = H5Dwrite(
          set, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
      if (set >= 0)
        H5Dclose(set);
      H5Pclose(links);
      H5Sclose(space);
      if (status < 0)
        throw OutputError("cannot write entry '" + name + "' of the checkpoint "
                          + path
                          + " (HDF5 refused it while building the file in "
                            "memory: out of memory?)");
    }

    hid_t
    open(const std::string &path, const std::string &name) const
    {
      if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
        throw InputError("the checkpoint " + path + " has no entry '" + name
                         + "': it was written by another version of crater "
                           "or for another scene");
      const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
      if (set < 0)
        throw InputError("the checkpoint " + path + " has an unreadable entry '"
                         + name + "'");
      return set;
    }

    std::size_t
    length(const std::string &path, const std::string &name) const
    {
      const hid_t set     = open(path, name);
      const hid_t space   = H5Dget_space(set);
      hsize_t     dims[1] = {0};
      H5Sget_simple_extent_dims(space, dims, nullptr);
      H5Sclose(space);
      H5Dclose(set);
      return dims[0];
    }

    template <typename T>
    void
    read(const std::string &path,
         const std::string &name,
         T                 *data,
         std::size_t        n) const
    {
      const std::size_t stored = length(path, name);
      if (stored != n)
        throw InputError("the checkpoint " + path + " holds "
                         + std::to_string(stored) + " values for '" + name
                         + "', this run has " + std::to_string(n)
                         + ": it was written for another problem");
      if (n == 0)
        return;
      const hid_t  set = open(path, name);
      const herr_t status
        = H5Dread(set, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
      H5Dclose(set);
      if (status < 0)
        throw InputError("cannot read entry '" + name + "' of the checkpoint "
                         + path);
    }
  };



  Checkpoint::Checkpoint(const std::string &file, const Mode mode)
    : impl(std::make_unique<Impl>())
    , file_name(file)
    , mode(mode)
  {
    // HDF5 prints a stack for every failed call; the errors here are
    // reported by the caller with the file and entry instead.
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    if (mode == Mode::write)
      {
        // Built in memory and written by close() (base/hdf5_image.h: a
        // full disk must not meet HDF5 inside H5Fclose).
        impl->file = create_hdf5_image();
        if (impl->file < 0)
          throw OutputError("cannot create the checkpoint " + file
                            + " in memory (HDF5 refused)");
        try
          {
            put("format", std::string("crater checkpoint 4"));
          }
        catch (...)
          {
            H5Fclose(impl->file);
            impl->file = -1;
            throw;
          }
      }
    else if (mode == Mode::read)
      {
        // The system's reason first (missing, no permission), then HDF5's.
        errno = 0;
        if (!std::ifstream(file, std::ios::binary))
          throw InputError(
            "cannot open the checkpoint " + file + ": "
            + (errno != 0 ? std::strerror(errno) : "cannot be read"));
        impl->file = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        if (impl->file < 0)
          throw InputError("cannot open the checkpoint " + file
                           + ": HDF5 cannot open it (not an HDF5 file, "
                             "damaged, or locked by another process)");
        // A constructor that throws runs no destructor: close it here.
        bool ours = false;
        try
          {
            ours
              = has("format")
                && get_string("format") == std::string("crater checkpoint 4");
          }
        catch (...)
          {}
        if (!ours)
          {
            H5Fclose(impl->file);
            impl->file = -1;
            throw InputError("the file " + file
                             + " is not a checkpoint of this crater version");
          }
      }
  }



  Checkpoint::~Checkpoint()
  {
    // A checkpoint being written is in memory until close(): nothing of it
    // is on the disk to remove.
    if (impl->file >= 0)
      H5Fclose(impl->file);
  }



  void
  Checkpoint::close()
  {
    if (impl->file < 0)
      return;
    const hid_t file = impl->file;
    impl->file       = -1;
    if (mode != Mode::write)
      {
        H5Fclose(file);
        return;
      }
    // On the disk (fsync) before it replaces the last good checkpoint.
    write_hdf5_image(file, file_name, true);
  }



  template <typename T>
  void
  Checkpoint::put(const std::string &name, const T *d, std::size_t n)
  {
    if (mode != Mode::discard)
      impl->write(file_name, name, d, n);
  }
  void
  Checkpoint::put(const std::string &name, const std::string &text)
  {
    if (mode != Mode::discard)
      impl->write(file_name,
                  name,
                  reinterpret_cast<const std::uint8_t *>(text.data()),
                  text.size());
  }
  void
  Checkpoint::put(const std::string &name, const long long value)
  {
    if (mode != Mode::discard)
      impl->write(file_name, name, &value, 1);
  }



  template <typename T>
  void
  Checkpoint::get(const std::string &name, T *d, std::size_t n) const
  {
    impl->read(file_name, name, d, n);
  }
  std::size_t
  Checkpoint::length(const std::string &name) const
  {
    return impl->length(file_name, name);
  }
  bool
  Checkpoint::has(const std::string &name) const
  {
    return H5Lexists(impl->file, name.c_str(), H5P_DEFAULT) > 0;
  }
  std::string
  Checkpoint::get_string(const std::string &name) const
  {
    std::string text(length(name), '\0');
    impl->read(file_name,
               name,
               reinterpret_cast<std::uint8_t *>(text.data()),
               text.size());
    return text;
  }
  long long
  Checkpoint::get_integer(const std::string &name) const
  {
    long long v = 0;
    impl->read(file_name, name, &v, 1);
    return v;
  }

  template void
  Checkpoint::put(const std::string &, const double *, std::size_t);
  template void
  Checkpoint::put(const std::string &, const int *, std::size_t);
  template void
  Checkpoint::put(const std::string &, const unsigned int *, std::size_t);
  template void
  Checkpoint::put(const std::string &, const std::uint8_t *, std::size_t);
  template void
  Checkpoint::get(const std::string &, double *, std::size_t) const;
  template void
  Checkpoint::get(const std::string &, int *, std::size_t) const;
  template void
  Checkpoint::get(const std::string &, unsigned int *, std::size_t) const;
  template void
  Checkpoint::get(const std::string &, std::uint8_t *, std::size_t) const;
} // namespace crater
