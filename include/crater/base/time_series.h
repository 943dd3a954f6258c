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
   */
  class TimeSeries
  {
  public:
    /** Open @p file for writing (throws naming the file if it cannot). */
    explicit TimeSeries(const std::string &file);

    void
    add(const std::string &column, double value);
    void
    add(const std::string &column, long long value);

    /** Write the row (and, the first time, the header) and start a new one. */
    void
    end_row();

    /** Column names, in order (empty before the first row). */
    const std::vector<std::string> &
    columns() const
    {
      return names;
    }

  private:
    std::string              file_name;
    std::ofstream            out;
    std::vector<std::string> names, row_names, row_values;
  };
} // namespace crater

#endif
