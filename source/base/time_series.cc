#include <crater/base/output_files.h>
#include <crater/base/time_series.h>

#include <cerrno>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace crater
{
  TimeSeries::TimeSeries(const std::string &file)
    : file_name(file)
  {
    errno = 0;
    out.open(file + ".part");
    if (!out)
      throw OutputError("cannot write '" + file + ".part': " + system_reason());
  }



  void
  TimeSeries::check() const
  {
    if (!out)
      throw OutputError("writing '" + file_name
                        + ".part' failed: " + system_reason());
  }



  void
  TimeSeries::close()
  {
    if (closed || file_name.empty())
      return;
    closed = true;
    out.close();
    check();
    commit_part_file(file_name);
  }



  std::string
  TimeSeries::text()
  {
    if (file_name.empty())
      return "";
    out.flush();
    check();
    std::ifstream      in(file_name + ".part", std::ios::binary);
    std::ostringstream all;
    all << in.rdbuf();
    if (!in && !in.eof())
      throw OutputError("cannot read back '" + file_name
                        + ".part': " + system_reason());
    return all.str();
  }



  void
  TimeSeries::resume(const std::string &earlier)
  {
    if (file_name.empty())
      return;
    errno = 0;
    out << earlier;
    out.flush();
    check();
    // The header is the first line: the columns every row must keep.
    names.clear();
    const std::string  header = earlier.substr(0, earlier.find('\n'));
    std::istringstream columns(header);
    for (std::string name; std::getline(columns, name, ',');)
      names.push_back(name);
  }



  void
  TimeSeries::add(const std::string &column, const double value)
  {
    std::ostringstream o;
    o << std::setprecision(10) << value;
    row_names.push_back(column);
    row_values.push_back(o.str());
  }



  void
  TimeSeries::add(const std::string &column, const long long value)
  {
    row_names.push_back(column);
    row_values.push_back(std::to_string(value));
  }



  void
  TimeSeries::end_row()
  {
    errno = 0;
    if (file_name.empty())
      {
        row_names.clear();
        row_values.clear();
        return;
      }
    if (names.empty())
      {
        names = row_names;
        for (std::size_t k = 0; k < names.size(); ++k)
          out << (k > 0 ? "," : "") << names[k];
        out << "\n";
      }
    else if (row_names != names)
      throw std::logic_error("time series " + file_name
                             + ": a row's columns differ from the header's");
    for (std::size_t k = 0; k < row_values.size(); ++k)
      out << (k > 0 ? "," : "") << row_values[k];
    out << "\n" << std::flush;
    check();
    row_names.clear();
    row_values.clear();
  }
} // namespace crater
