#ifndef crater_base_time_series_h
#define crater_base_time_series_h

#include <fstream>
#include <string>
#include <vector>

namespace crater
{
  /**
   * DIR/time_series.csv as keyed columns: each row is a list of (name with
   * unit, value) added by whoever owns the figure (the driver, the coupled
   * step, the scene). The first row writes the header, so the header and the
   * rows come from one list; a later row with other columns is a bug and
   * throws. Numbers are written with 10 significant digits.
   *
   * While the run goes the rows go to FILE.part, each row flushed whole (a
   * crash leaves complete rows there); close() renames it onto FILE when
   * the run ends (completed, failed or interrupted), so FILE never holds
   * half a run. Write errors throw OutputError naming the file.
   */
  class TimeSeries
  {
  public:
    /** Open FILE.part for writing (throws naming the file if it cannot). */
    explicit TimeSeries(const std::string &file);
    /** A series that keeps nothing (the MPI ranks other than 0). */
    TimeSeries() = default;
    /** Without close(), FILE.part stays as it is. */
    ~TimeSeries() = default;

    void
    add(const std::string &column, double value);
    void
    add(const std::string &column, long long value);

    /** Write the row (and, the first time, the header) and start a new one. */
    void
    end_row();

    /** Flush, check and rename FILE.part onto FILE (idempotent). */
    void
    close();

    /** Everything written so far (header and rows), for a checkpoint. */
    std::string
    text();
    /** Start a resumed run's file with @p earlier (a checkpoint's text()):
     * the rows after it continue the same columns. */
    void
    resume(const std::string &earlier);
    /** Column names, in order (empty before the first row). */
    const std::vector<std::string> &
    columns() const
    {
      return names;
    }

  private:
    void
    check() const;

    std::string              file_name;
    bool                     closed = false;
    std::ofstream            out;
    std::vector<std::string> names, row_names, row_values;
  };
} // namespace crater

#endif
