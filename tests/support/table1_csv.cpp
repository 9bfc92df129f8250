#include "support/table1_csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace voussoir::support {

std::string PaperRow::input_stem() const {
  return input.empty() ? "" : std::filesystem::path(input).stem().string();
}

std::string PaperRow::label() const {
  return fmt::format("#{} {} (fig. {}, τ {})", index, surface, fig, tau);
}

std::filesystem::path table1_csv() {
  return std::filesystem::path(VOUSSOIR_SOURCE_DIR) / "datasets" / "paper" / "table1.csv";
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(s);
  while (std::getline(in, field, sep)) out.push_back(field);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

namespace {

/// The numbers of one row from its printed fields.
void parse_numbers(PaperRow& r) {
  const auto& f = r.printed;
  r.tau = std::stod(f.at("tau"));
  r.n = std::stoi(f.at("N"));
  r.ke = std::stoi(f.at("K_E"));
  r.kd = std::stoi(f.at("K_D"));
  r.kf = std::stoi(f.at("K_F"));
  r.ks = std::stoi(f.at("K_S"));
  r.n_over_ks = std::stod(f.at("N_over_K_S"));
  for (const ErrorDefinition& d : kErrors)
    r.errors.*d.value = std::stod(f.at(std::string(d.json_key)));
  r.optim_mesh_min = std::stod(f.at("optim_mesh_min"));
  r.optim_angle_min = std::stod(f.at("optim_angle_min"));
}

}  // namespace

std::vector<PaperRow> read_table1(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read Table 1");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path.string() + ": empty file");
  const std::vector<std::string> header = split(trim(line), ',');
  for (const char* name :
       {"fig", "surface", "tau", "N", "K_E", "K_D", "K_F", "K_S", "N_over_K_S", "C_avg_deg",
        "C_max_deg", "G_avg", "G_max", "O_avg", "O_max", "optim_mesh_min", "optim_angle_min",
        "upstream_input", "upstream_result"})
    if (std::find(header.begin(), header.end(), name) == header.end())
      throw std::runtime_error(fmt::format("{}:1: no column '{}'", path.string(), name));
  std::vector<PaperRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    line = trim(line);
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line, ',');
    if (f.size() != header.size())
      throw std::runtime_error(fmt::format("{}:{}: {} fields, the header has {}", path.string(),
                                           line_no, f.size(), header.size()));
    PaperRow r;
    r.index = static_cast<int>(rows.size()) + 1;
    for (std::size_t i = 0; i < header.size(); ++i) r.printed[header[i]] = f[i];
    r.fig = r.printed["fig"];
    r.surface = r.printed["surface"];
    try {
      parse_numbers(r);
    } catch (const std::exception&) {
      throw std::runtime_error(
          fmt::format("{}:{}: a number field does not parse", path.string(), line_no));
    }
    r.input = r.printed["upstream_input"];
    r.result = r.printed["upstream_result"];
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace voussoir::support
