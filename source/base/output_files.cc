#include <crater/base/input.h>
#include <crater/base/output_files.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>

namespace crater
{
  std::string
  system_reason()
  {
    return errno != 0 ? std::string(std::strerror(errno)) : "write failed";
  }



  void
  commit_part_file(const std::string &file)
  {
    const std::string part = file + ".part";
    std::error_code   ec;
    std::filesystem::rename(part, file, ec);
    if (ec)
      {
        std::error_code ignored;
        std::filesystem::remove(part, ignored);
        throw OutputError("cannot rename '" + part + "' to '" + file
                          + "': " + ec.message());
      }
  }



  void
  write_file(const std::string                         &file,
             const std::function<void(std::ostream &)> &write)
  {
    const std::string part = file + ".part";
    {
      errno = 0;
      std::ofstream out(part, std::ios::binary);
      if (!out)
        throw OutputError("cannot write '" + part + "': " + system_reason());
      bool        failed = false;
      std::string what;
      try
        {
          write(out);
          out.flush();
          out.close();
        }
      catch (const std::exception &e) // writers that check their stream
        {                             // themselves (deal.II: ExcIO)
          failed = true;
          what   = e.what();
        }
      if (failed || !out)
        {
          const std::string reason
            = errno != 0 || what.empty() ? system_reason() : what;
          std::error_code ignored;
          std::filesystem::remove(part, ignored);
          throw OutputError("writing '" + file + "' failed: " + reason);
        }
    }
    commit_part_file(file);
  }



  std::string
  unwritable_directory(const std::string &directory)
  {
    // A probe file says it plainly before any work is done (root passes
    // every permission check, not a read-only file system or a quota).
    if (!std::filesystem::is_directory(directory))
      return "no such directory";
    const std::string probe = directory + "/.crater_write_test";
    errno                   = 0;
    std::ofstream out(probe);
    out << "crater\n";
    out.close();
    const std::string why = out ? "" : system_reason();
    std::error_code   ec;
    std::filesystem::remove(probe, ec);
    return why;
  }



  unsigned int
  prepare_output_directory(const std::string &directory,
                           const std::string &entry,
                           const std::string &keep)
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(directory, ec);
    if (ec || !fs::is_directory(directory))
      throw InputError("entry '" + entry + "' has the value '" + directory
                       + "', but the directory cannot be created"
                       + (ec ? ": " + ec.message() : std::string("")) + ".");
    if (const std::string why = unwritable_directory(directory); !why.empty())
      throw InputError("entry '" + entry + "' has the value '" + directory
                       + "', but the directory is not writable: " + why + ".");

    // What crater writes, by name, and those names' .part files.
    static const std::regex ours(
      "(summary\\.json|time_series\\.csv|parameters\\.prm|point\\.csv|"
      "stress_profile\\.csv|checkpoint\\.h5|impacts\\.csv|"
      "(particles|impactor)(_[0-9]{5,}\\.(vtu|h5)|\\.pvd|\\.xdmf)|"
      "heightmap_[0-9]{5,}\\.(csv|h5)|heightmaps\\.xdmf)"
      "(\\.part)?");
    unsigned int removed = 0;
    for (const auto &f : fs::directory_iterator(directory))
      {
        if (!f.is_regular_file()
            || !std::regex_match(f.path().filename().string(), ours))
          continue;
        // The parameter file of this run may sit among the results
        // (crater out/parameters.prm --output out): never remove it.
        if (!keep.empty() && fs::equivalent(f.path(), keep, ec))
          continue;
        if (!fs::remove(f.path(), ec) || ec)
          throw InputError("entry '" + entry + "' has the value '" + directory
                           + "', but the earlier run's file '"
                           + f.path().string() + "' cannot be removed"
                           + (ec ? ": " + ec.message() : std::string(""))
                           + ".");
        ++removed;
      }
    return removed;
  }
} // namespace crater
