#include <crater/base/hdf5_image.h>
#include <crater/base/output_files.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <fcntl.h>
#include <new>
#include <string>
#include <unistd.h>
#include <vector>

namespace crater
{
  hid_t
  create_hdf5_image()
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
    // Grown in steps of 16 MiB; nothing goes to a file (backing store off).
    H5Pset_fapl_core(access, 16 << 20, 0);
    // The core driver knows open files by name: each image its own, so
    // that one left open (an exception between create and write) cannot
    // block the next.
    static std::atomic<unsigned long> count{0};
    const std::string                 name
      = "crater-in-memory-" + std::to_string(++count) + ".h5";
    const hid_t file
      = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
    H5Pclose(access);
    return file;
  }



  void
  write_hdf5_image(const hid_t file, const std::string &path, const bool sync)
  {
    std::vector<char> image;
    bool              ok   = H5Fflush(file, H5F_SCOPE_GLOBAL) >= 0;
    const ssize_t     size = ok ? H5Fget_file_image(file, nullptr, 0) : -1;
    try
      {
        if (size > 0)
          {
            image.resize(size);
            ok = H5Fget_file_image(file, image.data(), image.size()) == size;
          }
      }
    catch (const std::bad_alloc &)
      {
        ok = false; // the copy of the image did not fit in memory
      }
    ok = H5Fclose(file) >= 0 && ok && size > 0;
    if (!ok)
      throw OutputError("writing '" + path
                        + "' failed: HDF5 could not build the file in memory "
                          "(out of memory?)");

    const std::string part = path + ".part";
    errno                  = 0;
    const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
      throw OutputError("cannot write '" + part + "': " + system_reason());
    std::size_t done = 0;
    while (done < image.size())
      {
        const ssize_t n = ::write(fd, image.data() + done, image.size() - done);
        if (n < 0 && errno == EINTR)
          continue;
        if (n <= 0)
          break;
        done += n;
      }
    const std::string reason = system_reason();
    bool              whole  = done == image.size();
    if (whole && sync)
      whole = ::fsync(fd) == 0;
    whole = ::close(fd) == 0 && whole;
    if (!whole)
      {
        const std::string why = done < image.size() ? reason : system_reason();
        std::remove(part.c_str());
        throw OutputError("writing '" + path + "' failed: " + why);
      }
    commit_part_file(path);
  }
} // namespace crater
