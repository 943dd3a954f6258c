#ifndef crater_base_hdf5_image_h
#define crater_base_hdf5_image_h

#include <hdf5.h>
#include <string>

namespace crater
{
  /**
   * An HDF5 file that lives in memory (the core driver without a backing
   * store) until write_hdf5_image() puts it on the disk. HDF5 1.10 cannot
   * recover from a write that fails inside H5Fclose (a full disk, a file
   * size limit): the half-closed file crashes the library's own shutdown in
   * MPI_Finalize. Built in memory, HDF5 never meets the disk; crater writes
   * the image and sees every failure. Negative if HDF5 refused.
   */
  hid_t
  create_hdf5_image();

  /**
   * Close the in-memory @p file and write its bytes atomically to @p path
   * (PATH.part, then renamed; fsync'ed before the rename if @p sync). The
   * handle is closed whatever happens; OutputError naming the path and the
   * system's reason on failure, with no .part file left.
   */
  void
  write_hdf5_image(hid_t file, const std::string &path, bool sync);
} // namespace crater

#endif
