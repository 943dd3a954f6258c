#ifndef crater_base_output_files_h
#define crater_base_output_files_h

#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>

namespace crater
{
  /**
   * A result file that could not be written (disk full, file size limit,
   * permissions): the message names the path and the system's reason. The
   * run stops with a non-zero exit code.
   */
  class OutputError : public std::runtime_error
  {
  public:
    explicit OutputError(const std::string &message)
      : std::runtime_error(message)
    {}
  };

  /**
   * Write @p file through @p write into FILE.part, check that the stream
   * took every byte (no write error: disk full, file size limit), then rename
   * it onto FILE. A reader (ParaView, a script) sees the old file or the
   * complete new one, never half of it; on failure the .part file is
   * removed and OutputError is thrown naming the file and the reason.
   */
  void
  write_file(const std::string                         &file,
             const std::function<void(std::ostream &)> &write);

  /**
   * Rename the finished FILE.part onto @p file (OutputError naming both if
   * that fails; the .part file is then removed): the last step of every
   * atomic write.
   */
  void
  commit_part_file(const std::string &file);

  /** The system's reason for the last failed write, for messages. */
  std::string
  system_reason();

  /** Why files cannot be written into @p directory (it is missing, not
   * writable, on a read-only or full file system); "" if they can. */
  std::string
  unwritable_directory(const std::string &directory);

  /**
   * Make @p directory ready for a run's results: create it (InputError naming
   * @p entry if that is impossible or it is not writable) and remove the
   * files an earlier crater run left there, by crater's own names:
   * summary.json, time_series.csv, parameters.prm, point.csv,
   * stress_profile.csv, checkpoint.h5, particles.pvd, impactor.pvd,
   * particles.xdmf, particles_NNNNN.vtu, particles_NNNNN.h5,
   * impactor_NNNNN.vtu, a stream's impacts.csv, heightmap_NNNNN.csv and
   * .h5 and heightmaps.xdmf, and their .part files, so that a reused directory
   * never mixes two runs. Other files are not touched, nor @p keep (the
   * run's parameter file, if it lies there). A file that cannot be removed
   * is an InputError. Returns how many files were removed.
   */
  unsigned int
  prepare_output_directory(const std::string &directory,
                           const std::string &entry,
                           const std::string &keep = "");
} // namespace crater

#endif
