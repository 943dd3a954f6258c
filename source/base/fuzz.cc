#include <crater/app/driver.h>
#include <crater/base/fuzz.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <random>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace crater
{
  namespace
  {
    namespace fs = std::filesystem;

    /** Values that have broken parsers before, and their relatives. */
    const std::vector<std::string> edge_values
      = {"",           "0",           "-0",         "-1",         "1",
         "0.5",        "1e-300",      "-1e-300",    "1e300",      "1e308",
         "1e309",      "nan",         "NaN",        "inf",        "-inf",
         "abc",        "1,2",         "1, 2, 3",    "1, 2, 3, 4", "0, 0, 0",
         "nan, 0, 0",  "1e6",         "2",          "3",          "true",
         "false",      "x-",          "x-, y+",     "z=0",        "x=1e-6",
         "4294967296", "-2147483649", "0x10",       "1e",         ".",
         "--1",        "é",           "\"quoted\"", "#",          "\\",
         "end",        "  7  ",       "block",      "impact",     "JH-2",
         "elastic",    "flaws",       "rigid",      "1e-12",      "1e-9",
         "100",        "90",          "1e-6 1e-6",  "5e-324"};

    std::string
    random_number(std::mt19937_64 &rng)
    {
      std::uniform_real_distribution<double> mant(-10, 10);
      std::uniform_int_distribution<int>     expo(-320, 310);
      std::ostringstream                     o;
      o << mant(rng) << "e" << expo(rng);
      return o.str();
    }

    std::vector<std::string>
    lines_of(const std::string &text)
    {
      std::vector<std::string> lines;
      std::stringstream        in(text);
      std::string              line;
      while (std::getline(in, line))
        lines.push_back(line);
      return lines;
    }

    std::string
    join(const std::vector<std::string> &lines)
    {
      std::string text;
      for (const auto &l : lines)
        text += l + "\n";
      return text;
    }

    /** One mutation of prm text. */
    std::string
    mutate(const std::string &text, std::mt19937_64 &rng)
    {
      auto       lines = lines_of(text);
      const auto pick  = [&](std::size_t n) {
        return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
      };
      const auto value = [&]() {
        return pick(4) == 0 ? random_number(rng) :
                              edge_values[pick(edge_values.size())];
      };
      switch (pick(9))
        {
          case 0: // replace the value of a "set" line
          case 1:
            case 2: {
              std::vector<std::size_t> sets;
              for (std::size_t i = 0; i < lines.size(); ++i)
                if (lines[i].find("set ") != std::string::npos
                    && lines[i].find('=') != std::string::npos)
                  sets.push_back(i);
              if (sets.empty())
                break;
              std::string &l = lines[sets[pick(sets.size())]];
              l              = l.substr(0, l.find('=') + 1) + " " + value();
              break;
            }
          case 3: // delete a line
            if (!lines.empty())
              lines.erase(lines.begin() + pick(lines.size()));
            break;
          case 4: // duplicate or swap lines
            if (lines.size() > 1)
              {
                const auto a = pick(lines.size()), b = pick(lines.size());
                if (pick(2) == 0)
                  lines.insert(lines.begin() + b, lines[a]);
                else
                  std::swap(lines[a], lines[b]);
              }
            break;
          case 5: // open or close a subsection somewhere
            lines.insert(lines.begin() + pick(lines.size() + 1),
                         pick(2) == 0 ? "end" : "subsection " + value());
            break;
            case 6: // a byte flipped, inserted or deleted
            {
              std::string t = join(lines);
              if (t.empty())
                return t;
              const auto k = pick(t.size());
              switch (pick(3))
                {
                  case 0:
                    t[k] = char(pick(256));
                    break;
                  case 1:
                    t.insert(t.begin() + k, char(pick(128)));
                    break;
                  default:
                    t.erase(k, 1);
                }
              return t;
            }
          case 7: // cut short
            return text.substr(0, pick(text.size() + 1));
          default: // a set line of an entry that does not exist
            lines.insert(lines.begin() + pick(lines.size() + 1),
                         "  set " + value() + " = " + value());
        }
      return join(lines);
    }

    /** A --set string: an entry of the file, a value, a bad form now and
     * then. */
    std::string
    mutate_set(const std::string &text, std::mt19937_64 &rng)
    {
      const auto pick = [&](std::size_t n) {
        return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
      };
      std::vector<std::string> path, entries;
      for (const auto &l : lines_of(text))
        {
          const auto b = l.find_first_not_of(" \t");
          if (b == std::string::npos)
            continue;
          const std::string s = l.substr(b);
          if (s.rfind("subsection ", 0) == 0)
            path.push_back(s.substr(11));
          else if (s == "end" && !path.empty())
            path.pop_back();
          else if (s.rfind("set ", 0) == 0 && s.find('=') != std::string::npos)
            {
              std::string name = s.substr(4, s.find('=') - 4);
              while (!name.empty() && name.back() == ' ')
                name.pop_back();
              std::string full;
              for (const auto &p : path)
                full += p + "/";
              entries.push_back(full + name);
            }
        }
      const std::string entry
        = entries.empty() ? "Run/Scene" : entries[pick(entries.size())];
      const std::string value = pick(4) == 0 ?
                                  random_number(rng) :
                                  edge_values[pick(edge_values.size())];
      switch (pick(8))
        {
          case 0:
            return entry + value; // no '='
          case 1:
            return "/" + entry + "=" + value;
          case 2:
            return entry.substr(0, entry.rfind('/') + 1) + "=" + value;
          default:
            return entry + "=" + value;
        }
    }

    /** The same entries as deal.II's JSON: {"Sub": {"Entry": "value"}}. */
    std::string
    to_json(const std::string &text)
    {
      std::string              json = "{";
      std::vector<std::string> open;
      bool                     first = true;
      for (const auto &l : lines_of(text))
        {
          const auto b = l.find_first_not_of(" \t");
          if (b == std::string::npos || l[b] == '#')
            continue;
          const std::string s = l.substr(b);
          if (s.rfind("subsection ", 0) == 0)
            {
              json += (first ? "" : ",") + std::string("\"") + s.substr(11)
                      + "\": {";
              first = true;
              open.push_back(s);
            }
          else if (s == "end" && !open.empty())
            {
              json += "}";
              first = false;
              open.pop_back();
            }
          else if (s.rfind("set ", 0) == 0 && s.find('=') != std::string::npos)
            {
              std::string name = s.substr(4, s.find('=') - 4);
              while (!name.empty() && name.back() == ' ')
                name.pop_back();
              std::string v = s.substr(s.find('=') + 1);
              while (!v.empty() && v.front() == ' ')
                v.erase(0, 1);
              json += (first ? "" : ",") + std::string("\"") + name + "\": \""
                      + v + "\"";
              first = false;
            }
        }
      for (std::size_t k = 0; k < open.size(); ++k)
        json += "}";
      return json + "}\n";
    }

    /**
     * Run `crater FILE --check ARGS` in a child; the outcome's name.
     * The parent never starts OpenMP threads, so the child may.
     */
    std::string
    run_child(const std::vector<std::string> &arguments, const double timeout)
    {
      const pid_t child = fork();
      if (child == 0)
        {
          // No output: the refusals are the expected case.
          std::ostringstream out, err;
          const int          code = run_application(arguments, out, err);
          _exit(code);
        }
      if (child < 0)
        return "fork failed";
      const auto start  = std::chrono::steady_clock::now();
      int        status = 0;
      while (true)
        {
          const pid_t done = waitpid(child, &status, WNOHANG);
          if (done == child)
            break;
          const double t = std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - start)
                             .count();
          if (t > timeout)
            {
              kill(child, SIGKILL);
              waitpid(child, &status, 0);
              return "hang";
            }
          usleep(t < 0.05 ? 200 : 2000);
        }
      if (WIFSIGNALED(status))
        return std::string("crash (signal ") + std::to_string(WTERMSIG(status))
               + ")";
      const int code = WEXITSTATUS(status);
      if (code == 0)
        return "accepted";
      if (code == 2)
        return "refused";
      return "exit " + std::to_string(code);
    }
  } // namespace



  FuzzReport
  fuzz_parameter_front_end(const FuzzOptions &options, std::ostream &log)
  {
    const auto wall0 = std::chrono::steady_clock::now();
    std::vector<std::pair<std::string, std::string>> corpus;
    for (const auto &f : fs::recursive_directory_iterator(options.corpus))
      if (f.path().extension() == ".prm")
        {
          std::ifstream     in(f.path());
          std::stringstream text;
          text << in.rdbuf();
          corpus.emplace_back(f.path().filename().string(), text.str());
        }
    std::sort(corpus.begin(),
              corpus.end()); // independent of the directory order
    FuzzReport report;
    if (corpus.empty())
      {
        report.findings.push_back("no .prm files in " + options.corpus);
        return report;
      }
    fs::create_directories(options.work);
    std::mt19937_64 rng(options.seed);
    const auto      pick = [&](std::size_t n) {
      return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
    };
    for (unsigned long k = 0; k < options.inputs; ++k)
      {
        const auto &[name, original]   = corpus[pick(corpus.size())];
        std::string        text        = original;
        const unsigned int n_mutations = 1 + pick(4);
        for (unsigned int m = 0; m < n_mutations; ++m)
          text = mutate(text, rng);
        std::vector<std::string> sets;
        for (unsigned int s = pick(3) == 0 ? 1 + pick(3) : 0; s > 0; --s)
          sets.push_back(mutate_set(original, rng));
        const bool        json = pick(10) == 0;
        const std::string file
          = options.work + "/input" + (json ? ".json" : ".prm");
        std::ofstream(file, std::ios::binary) << (json ? to_json(text) : text);

        std::vector<std::string> args = {file, "--check"};
        for (const auto &s : sets)
          args.insert(args.end(), {"--set", s});
        // Bounded work per input: small scenes, one thread, no files.
        args.insert(
          args.end(),
          {"--set", "Run/Maximum particles=30000", "--set", "Run/Threads=1"});
        const std::string outcome = run_child(args, options.timeout);
        ++report.outcomes[outcome];
        if (outcome != "accepted" && outcome != "refused")
          {
            const std::string kept = options.work + "/finding_"
                                     + std::to_string(k)
                                     + (json ? ".json" : ".prm");
            fs::copy_file(file, kept, fs::copy_options::overwrite_existing);
            std::string line = outcome + ": " + kept + " (from " + name + ")";
            for (const auto &s : sets)
              line += " --set \"" + s + "\"";
            report.findings.push_back(line);
            log << "  " << line << "\n" << std::flush;
          }
        if ((k + 1) % 10000 == 0)
          log << "  " << k + 1 << " inputs, " << report.findings.size()
              << " findings\n"
              << std::flush;
      }
    report.wall
      = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0)
          .count();
    return report;
  }
} // namespace crater
