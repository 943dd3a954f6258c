#include <crater/base/input.h>
#include <crater/io/keyword.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <vector>

namespace crater
{
  namespace io
  {
    namespace
    {
      /** A consistent unit system: its mass, length and time in SI. */
      struct Units
      {
        double      mass, length, time;
        std::string name;
        double
        stress() const
        {
          return mass / (length * time * time);
        }
        double
        density() const
        {
          return mass / (length * length * length);
        }
      };

      std::string
      lower(std::string s)
      {
        std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) {
          return std::tolower(c);
        });
        return s;
      }

      std::string
      trim(const std::string &s)
      {
        const auto b = s.find_first_not_of(" \t\r");
        if (b == std::string::npos)
          return "";
        return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
      }

      /** The systems by name (LS-DYNA's usual consistent sets). */
      Units
      named_units(const std::string &name)
      {
        static const std::map<std::string, Units> systems
          = {{"si", {1, 1, 1, "SI (kg, m, s)"}},
             {"kg-m-s", {1, 1, 1, "SI (kg, m, s)"}},
             {"g-cm-us", {1e-3, 1e-2, 1e-6, "g, cm, us"}},
             {"kg-mm-ms", {1, 1e-3, 1e-3, "kg, mm, ms"}},
             {"tonne-mm-s", {1e3, 1e-3, 1, "tonne, mm, s"}},
             {"g-mm-ms", {1e-3, 1e-3, 1e-3, "g, mm, ms"}}};
        const auto it = systems.find(lower(name));
        if (it == systems.end())
          throw InputError("--units '" + name
                           + "' is not a unit system crater knows: SI "
                             "(kg-m-s), g-cm-us, kg-mm-ms, tonne-mm-s or "
                             "g-mm-ms.");
        return it->second;
      }

      /** *CONTROL_UNITS' LENGTH, TIME, MASS names in SI. */
      Units
      control_units(const std::vector<std::string> &f, const std::string &file)
      {
        static const std::map<std::string, double> length
          = {{"m", 1}, {"mm", 1e-3}, {"cm", 1e-2}, {"um", 1e-6}, {"km", 1e3}};
        static const std::map<std::string, double> time = {
          {"s", 1}, {"sec", 1}, {"ms", 1e-3}, {"us", 1e-6}, {"micro_s", 1e-6}};
        static const std::map<std::string, double> mass = {{"kg", 1},
                                                           {"g", 1e-3},
                                                           {"mg", 1e-6},
                                                           {"mtrc_ton", 1e3},
                                                           {"ton", 1e3},
                                                           {"tonne", 1e3}};
        const auto get = [&](const std::map<std::string, double> &table,
                             const std::size_t                    k,
                             const std::string                   &field) {
          const std::string v  = k < f.size() ? lower(f[k]) : "";
          const auto        it = table.find(v);
          if (it == table.end())
            throw InputError("in " + file + ": *CONTROL_UNITS field " + field
                             + " is '" + v
                             + "', which crater cannot convert; give the "
                               "units with --units instead.");
          return it->second;
        };
        Units u{get(mass, 2, "MASS"),
                get(length, 0, "LENGTH"),
                get(time, 1, "TIME"),
                ""};
        u.name = lower(f[2]) + ", " + lower(f[0]) + ", " + lower(f[1])
                 + " (*CONTROL_UNITS)";
        return u;
      }

      /** A data line's fields: comma-separated (free format) or 10
       * characters each (fixed format, 8 to a line). */
      std::vector<std::string>
      fields(const std::string &line)
      {
        std::vector<std::string> f;
        if (line.find(',') != std::string::npos)
          {
            std::istringstream in(line);
            for (std::string item; std::getline(in, item, ',');)
              f.push_back(trim(item));
          }
        else
          for (std::size_t k = 0; k < 8 && k * 10 < line.size(); ++k)
            f.push_back(trim(line.substr(k * 10, 10)));
        return f;
      }

      /** One *MAT_110 card as read. */
      struct Card
      {
        std::string              keyword, title;
        std::vector<std::string> values; // MID RO G A B C M N, EPS0 ..., D1 ...
        int                      line = 0;
      };

      const std::array<std::string, 20> names = {
        {"MID",   "RO",  "G",    "A",    "B",  "C",  "M",  "N",  "EPS0", "T",
         "SFMAX", "HEL", "PHEL", "BETA", "D1", "D2", "K1", "K2", "K3",   "FS"}};
      // The cards' layout: 8, 6 and 6 fields.
      constexpr std::array<unsigned int, 3> per_card = {{8, 6, 6}};

      /** What a keyword file holds for the import. */
      struct Deck
      {
        std::vector<Card>        cards;
        std::vector<std::string> other_keywords, unit_fields;
      };

      /** The *MAT_110 cards, *CONTROL_UNITS' fields and the other
       * keywords of @p file. */
      Deck
      read_deck(const std::string &file)
      {
        std::ifstream in(file);
        if (!in)
          throw InputError("--import-keyword: cannot open '" + file + "'.");
        Deck         deck;
        Card        *card       = nullptr;
        unsigned int card_lines = 0;
        bool         want_title = false, want_units = false;
        int          number = 0;
        for (std::string line; std::getline(in, line);)
          {
            ++number;
            if (!line.empty() && line.back() == '\r')
              line.pop_back();
            if (line.empty() || line[0] == '$')
              continue;
            if (line[0] == '*')
              {
                const std::string keyword = lower(trim(line));
                card                      = nullptr;
                want_units                = keyword == "*control_units";
                if (keyword.rfind("*mat_johnson_holmquist_ceramics", 0) == 0
                    || keyword.rfind("*mat_110", 0) == 0)
                  {
                    deck.cards.push_back({trim(line), "", {}, number});
                    card       = &deck.cards.back();
                    card_lines = 0;
                    want_title
                      = keyword.size() > 6
                        && keyword.substr(keyword.size() - 6) == "_title";
                  }
                else if (keyword != "*keyword" && keyword != "*end"
                         && keyword != "*control_units")
                  deck.other_keywords.push_back(trim(line));
                continue;
              }
            if (want_units)
              {
                deck.unit_fields = fields(line);
                want_units       = false;
              }
            if (!card)
              continue;
            if (want_title)
              {
                card->title = trim(line);
                want_title  = false;
                continue;
              }
            auto f = fields(line);
            f.resize(per_card[card_lines]);
            card->values.insert(card->values.end(), f.begin(), f.end());
            if (++card_lines == per_card.size())
              card = nullptr;
          }
        return deck;
      }

      /** The card of @p mid, or the only one. */
      const Card &
      choose_card(const Deck &deck, const int mid, const std::string &file)
      {
        if (deck.cards.empty())
          throw InputError("--import-keyword: '" + file
                           + "' has no *MAT_JOHNSON_HOLMQUIST_CERAMICS "
                             "(*MAT_110) card.");
        const Card *chosen = nullptr;
        std::string mids;
        for (const auto &c : deck.cards)
          {
            // A card without data lines has no MID to offer.
            const std::string m = c.values.empty() ? "(none)" : c.values[0];
            mids += (mids.empty() ? "" : ", ") + m;
            if (mid != 0 && m == std::to_string(mid))
              chosen = &c;
          }
        if (mid == 0 && deck.cards.size() == 1)
          chosen = &deck.cards[0];
        if (!chosen)
          throw InputError("--import-keyword: '" + file
                           + "' has *MAT_110 cards with MID " + mids
                           + (mid == 0 ? ": choose one with --mid N." :
                                         ", not " + std::to_string(mid) + "."));
        if (chosen->values.size() < names.size())
          throw InputError(
            "--import-keyword: the card " + chosen->keyword + " at line "
            + std::to_string(chosen->line) + " of '" + file + "' ends after "
            + std::to_string(chosen->values.size())
            + " of its 20 fields (three cards: MID RO G A B C M N; EPS0 T "
              "SFMAX HEL PHEL BETA; D1 D2 K1 K2 K3 FS).");
        return *chosen;
      }

      /** The card's numbers by name; a blank field is 0 (MAT_110 has no
       * defaults). */
      std::map<std::string, double>
      card_numbers(const Card &c, const std::string &file)
      {
        std::map<std::string, double> v;
        for (unsigned int k = 1; k < names.size(); ++k)
          {
            const std::string &text = c.values[k];
            double             x    = 0;
            std::size_t        used = 0;
            try
              {
                x = text.empty() ? 0.0 : std::stod(text, &used);
              }
            catch (...)
              {
                used = std::string::npos;
              }
            if ((!text.empty() && used != text.size()) || !std::isfinite(x))
              throw InputError("--import-keyword: field " + names[k] + " of "
                               + c.keyword + " (line " + std::to_string(c.line)
                               + " of '" + file + "') is '" + text
                               + "', not a number.");
            v[names[k]] = x;
          }
        return v;
      }

      /** Refuse what has no counterpart in crater, naming the field. */
      void
      refuse_unmappable(const Card &c, const std::map<std::string, double> &v)
      {
        if (v.at("FS") > 0)
          throw InputError(
            "--import-keyword: field FS of " + c.keyword + " is "
            + format_number(v.at("FS"))
            + ": FS > 0 deletes an element at that effective plastic "
              "strain, and crater's particles are never deleted. FS < 0 "
              "(failure in tension at -T (1 - D)) maps to Tensile failure = "
              "model; set it so, or remove the field to map FS = 0.");
        if (v.at("SFMAX") <= 0)
          throw InputError("--import-keyword: field SFMAX of " + c.keyword
                           + " is '" + c.values[10]
                           + "': a cap of zero leaves fractured glass no "
                             "strength at all; give the cap (1e20 leaves it "
                             "uncapped).");
        if (v.at("EPS0") <= 0 && v.at("C") != 0)
          throw InputError("--import-keyword: field EPS0 of " + c.keyword
                           + " is " + format_number(v.at("EPS0"))
                           + " with C = " + format_number(v.at("C"))
                           + ": the rate factor 1 + C ln(rate/EPS0) needs a "
                             "positive reference strain rate.");
      }

      std::string
      exact(const double x)
      {
        std::ostringstream o;
        o << std::setprecision(12) << x;
        return o.str();
      }

      /** The Material subsection in SI, with comments saying whence. */
      void
      write_subsection(const Card                          &c,
                       const Deck                          &deck,
                       const std::map<std::string, double> &v,
                       const Units                         &u,
                       const std::string                   &file,
                       std::ostream                        &out)
      {
        const double stress = u.stress(), rate = 1 / u.time;
        out << "# From " << c.keyword
            << (c.title.empty() ? "" : " '" + c.title + "'") << ", MID "
            << c.values[0] << ", in " << file << "\n"
            << "# (units " << u.name << ", converted to SI: stresses x "
            << exact(stress) << " Pa, density x " << exact(u.density())
            << " kg/m^3, EPS0 x " << exact(rate) << " 1/s).\n";
        if (v.at("FS") == 0)
          out << "# FS = 0: LS-DYNA keeps the element and holds the pressure "
                 "at -T (1 - D); crater's JH-2\n# fails the point there "
                 "(Tensile failure = model, LS-DYNA's FS < 0 rule), the "
                 "nearest it has.\n";
        for (const auto &k : deck.other_keywords)
          if (lower(k).rfind("*eos", 0) == 0)
            out << "# " << k
                << " is not read: *MAT_110 carries its own EOS (K1, K2, K3) "
                   "in its third card, as LS-DYNA reads it.\n";
        out << "subsection Material\n"
            << "  set Model           = JH-2\n"
            << "  set Density         = " << exact(v.at("RO") * u.density())
            << "\n"
            << "  set Tensile failure = model\n"
            << "  subsection JH-2\n";
        const std::array<std::pair<const char *, double>, 17> entries
          = {{{"G", stress},
              {"A", 1},
              {"B", 1},
              {"C", 1},
              {"M", 1},
              {"N", 1},
              {"EPS0", rate},
              {"T", stress},
              {"SFMAX", 1},
              {"HEL", stress},
              {"PHEL", stress},
              {"BETA", 1},
              {"D1", 1},
              {"D2", 1},
              {"K1", stress},
              {"K2", stress},
              {"K3", stress}}};
        for (const auto &[name, scale] : entries)
          out << "    set " << std::left << std::setw(5) << name << std::right
              << " = " << exact(v.at(name) * scale) << "\n";
        out << "  end\nend\n";
      }
    } // namespace



    void
    import_keyword_material(const std::string &file,
                            const std::string &units_name,
                            const int          mid,
                            std::ostream      &out)
    {
      const Deck  deck = read_deck(file);
      const Card &card = choose_card(deck, mid, file);
      const auto  v    = card_numbers(card, file);
      // The units: the command line's, else the file's *CONTROL_UNITS.
      Units u{};
      if (!units_name.empty())
        u = named_units(units_name);
      else if (deck.unit_fields.size() >= 3)
        u = control_units(deck.unit_fields, file);
      else
        throw InputError("--import-keyword: '" + file
                         + "' does not state its units (no *CONTROL_UNITS "
                           "card): give them with --units SI, g-cm-us, "
                           "kg-mm-ms, tonne-mm-s or g-mm-ms.");
      refuse_unmappable(card, v);
      write_subsection(card, deck, v, u, file, out);
    }
  } // namespace io
} // namespace crater
