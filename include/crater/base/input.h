#ifndef crater_base_input_h
#define crater_base_input_h

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace crater
{
  /**
   * An error in what the user gave us (parameter file, command line): it is
   * printed as one clear message without a stack trace, and the run exits with
   * a non-zero code before anything is written.
   */
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message)
      : std::runtime_error(message)
    {}
  };

  /**
   * Throw an InputError naming the entry, its value and what is allowed,
   * unless @p condition holds.
   */
  void
  require(bool               condition,
          const std::string &entry,
          const std::string &value,
          const std::string &allowed);

  /** require(value > 0, entry, value, "it must be positive"). */
  void
  require_positive(double value, const std::string &entry);

  /** What the command line asked for. */
  struct CommandLine
  {
    enum class Action
    {
      run,
      help,
      print_parameters,
      material_point,
      import_keyword
    };
    Action      action        = Action::run;
    bool        check_only    = false;
    bool        template_file = false; //< --print-parameters prm
    bool        verbose       = false; //< --verbose: the whole summary
    std::string units;                 //< --units of --import-keyword
    int         mid = 0;               //< --mid of --import-keyword
    std::string parameter_file;
    std::string output_directory;
    std::string restart_directory; //< --restart DIR: resume from its checkpoint
    std::vector<std::pair<std::string, std::string>> overrides;
  };

  /** Parse argv; bad syntax throws InputError. */
  CommandLine
  parse_command_line(const std::vector<std::string> &arguments);

  /** The text printed by `crater --help`. */
  std::string
  usage_text();

  /**
   * Read @p file into @p prm (all entries declared beforehand), then apply the
   * "Subsection/Entry=value" overrides. Unknown entries, wrong types, values
   * out of range and missing files become an InputError that names the file,
   * the entry and the value.
   */
  void
  read_parameters(
    dealii::ParameterHandler                               &prm,
    const std::string                                      &file,
    const std::vector<std::pair<std::string, std::string>> &overrides);

  /**
   * Throw an InputError if the entry @p path, or any entry under the
   * subsection @p path (nested names joined by '/', e.g. "Material/JH-2"),
   * was given a value other than its default: the run does not read that
   * subsection, for the reason
   * @p why ("the impact scene does not read it"), and a value there would be
   * ignored silently. Values are compared as numbers where they are numbers
   * ("0,0,0" equals "0, 0, 0").
   */
  void
  require_defaults(const dealii::ParameterHandler &prm,
                   const std::string              &path,
                   const std::string              &why);

  /** Every entry of @p prm as ("Subsection/Entry", value), nested
   * subsections joined by '/', in a fixed order. */
  std::vector<std::pair<std::string, std::string>>
  parameter_values(const dealii::ParameterHandler &prm);

  /** The names of the top-level subsections declared in @p prm. */
  std::vector<std::string>
  subsection_names(const dealii::ParameterHandler &prm);

  /** A number as the user would write it (%g, 6 digits): 1e-06, 0.3, 5. */
  std::string
  format_number(double value);

  /** Split "a, b ,c" into trimmed, non-empty items. */
  std::vector<std::string>
  split_list(const std::string &text, char separator = ',');

  /** Parse a point "x, y[, z]" with @p dim components; InputError if not. */
  std::vector<double>
  parse_components(const std::string &text,
                   unsigned int       dim,
                   const std::string &entry);
} // namespace crater

#endif
