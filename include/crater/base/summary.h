#ifndef crater_base_summary_h
#define crater_base_summary_h

#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace crater
{
  /**
   * A run stopped by a guard (Guards subsection) or an error in its time
   * loop, or a material point whose state turned non-finite; summary.json
   * ("status": "failed", "status_reason") and what the run had were written
   * before it was thrown. what() says what, where, when. Exit code 1.
   */
  class RunFailed : public std::runtime_error
  {
  public:
    explicit RunFailed(const std::string &message)
      : std::runtime_error(message)
    {}
  };

  /**
   * The figures of one run, written as DIR/summary.json. Keys carry their
   * SI unit (period_s, wave_speed_m_per_s); scripts read this file, so keys
   * are stable and values are plain numbers, booleans or strings.
   */
  class Summary
  {
  public:
    using Value = std::variant<double, long long, bool, std::string>;

    void
    set(const std::string &key, double value);
    void
    set(const std::string &key, long long value);
    void
    set(const std::string &key, unsigned int value)
    {
      set(key, static_cast<long long>(value));
    }
    void
    set(const std::string &key, bool value);
    void
    set(const std::string &key, const std::string &value);
    void
    set(const std::string &key, const char *value)
    {
      set(key, std::string(value));
    }

    bool
    has(const std::string &key) const;
    double
    number(const std::string &key) const;
    bool
    flag(const std::string &key) const;

    /** JSON text, keys sorted. */
    std::string
    to_json() const;
    void
    write(const std::string &file) const;

    const std::map<std::string, Value> &
    entries() const
    {
      return values;
    }

  private:
    std::map<std::string, Value> values;
  };
} // namespace crater

#endif
