#include "voussoir/export/shell_files.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>

#include "voussoir/io/detail/json_file.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/metrics/detail/error_json.h"
#include "voussoir/metrics/report.h"
#include "voussoir/optimize/detail/fidelity_json.h"

namespace voussoir {

namespace {

using nlohmann::json;

/// Throws InputError unless `dir` is an existing directory.
void check_shell_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  const auto type = std::filesystem::status(dir, ec).type();
  if (type == std::filesystem::file_type::not_found)
    throw InputError(dir.string(), 0,
                     "no such directory (give the output directory of `voussoir build` or "
                     "`voussoir run`)");
  if (type != std::filesystem::file_type::directory)
    throw InputError(dir.string(), 0,
                     "not a directory (give the output directory of `voussoir build` or "
                     "`voussoir run`)");
}

std::vector<TemplateShape> read_templates(const json& j, const std::filesystem::path& dir) {
  std::vector<TemplateShape> out;
  for (const json& t : j.at("templates")) {
    TemplateShape s;
    s.id = t.at("template").get<int>();
    s.count = t.at("count").get<int>();
    s.reference_element = t.at("reference_element").get<int>();
    s.volume = t.at("volume").get<double>();
    s.mesh = read_obj(dir / t.at("file").get<std::string>()).mesh;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<PlacedElement> read_elements(const json& j, std::size_t template_count) {
  std::vector<PlacedElement> out;
  for (const json& e : j.at("elements")) {
    PlacedElement p;
    p.element = e.at("element").get<int>();
    p.template_id = e.at("template").get<int>();
    p.transform = e.at("transform").get<std::array<double, 16>>();
    if (p.element != static_cast<int>(out.size()) || p.template_id < 0 ||
        p.template_id >= static_cast<int>(template_count))
      throw std::invalid_argument(
          fmt::format("element {} is out of order or names template {}", p.element, p.template_id));
    out.push_back(p);
  }
  return out;
}

std::vector<ContactMetrics> read_contacts(const json& metrics, std::size_t n) {
  std::vector<ContactMetrics> out;
  for (const json& c : metrics.at("contacts")) {
    ContactMetrics m;
    m.base_edge = c.at("base_edge").get<int>();
    m.element = c.at("elements").get<std::array<int, 2>>();
    m.face = c.at("faces").get<std::array<int, 2>>();
    const auto p = c.at("position").get<std::array<double, 3>>();
    m.position = {p[0], p[1], p[2]};
    m.contact_deg = c.at("C_deg").get<double>();
    m.gap = c.at("G").get<double>();
    m.overlap = c.at("O").get<double>();
    for (int e : m.element)
      if (e < 0 || e >= static_cast<int>(n))
        throw std::invalid_argument(fmt::format("a contact names element {}", e));
    out.push_back(m);
  }
  return out;
}

std::vector<double> worst_ratios(const ShellFiles& s) {
  std::vector<double> out(s.elements.size(), 0.0);
  const Thresholds& t = s.thresholds;
  for (const ContactMetrics& c : s.contacts) {
    double r = 0;  // the first largest, as std::max of a list
    for (std::size_t q = 0; q < kErrorQuantities.size(); ++q) {
      const double ratio =
          c.*kContactErrors[q] / t.*error_definition(kErrorQuantities[q].largest).threshold;
      if (q == 0 || r < ratio) r = ratio;
    }
    for (int e : c.element) out[e] = std::max(out[e], r);
  }
  return out;
}

}  // namespace

ShellFiles read_shell_files(const std::filesystem::path& dir) {
  check_shell_directory(dir);
  const std::filesystem::path file = dir / "build.json";
  const json j = detail::read_json_file(file, "run voussoir build or run first");
  ShellFiles s;
  s.dir = dir;
  try {
    const json& counts = j.at("counts");
    s.n = counts.at("N").get<int>(), s.ke = counts.at("K_E").get<int>();
    s.kd = counts.at("K_D").get<int>(), s.kf = counts.at("K_F").get<int>();
    const json& metrics = j.at("metrics");
    s.definition = metrics.at("definition").get<std::string>();
    json summary = metrics.at("summary");
    summary["eq3"] = metrics.at("pass").at("eq3");
    s.errors = detail::error_summary_from_json(summary, "metrics.summary");
    s.thresholds = detail::thresholds_from_json(metrics.at("thresholds"), "metrics.thresholds");
    s.templates = read_templates(j, dir);
    s.elements = read_elements(j, s.templates.size());
    s.contacts = read_contacts(metrics, s.elements.size());
    if (j.contains("fidelity")) {
      s.fidelity = detail::fidelity_from_json(j["fidelity"]);
      if (s.fidelity->face_distance.size() != s.elements.size())
        throw std::invalid_argument("fidelity.face_distance_h does not have one entry per element");
    }
  } catch (const json::exception& e) {
    throw InputError(file.string(), 0, fmt::format("not a build.json: {}", e.what()));
  } catch (const std::invalid_argument& e) {
    throw InputError(file.string(), 0, e.what());
  }
  s.worst_ratio = worst_ratios(s);
  return s;
}

Vec3 place(const std::array<double, 16>& m, Vec3 p) {
  return {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
          m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
}

std::string table1_line(const ShellFiles& s) {
  const double ks = static_cast<double>(s.templates.size());
  const ErrorSummary& e = s.errors;
  return fmt::format("N {}  K_E {}  K_D {}  K_F {}  K_S {}  N/K_S {:.1f}  {}  ({}; Eq. 3 {}){}",
                     s.n, s.ke, s.kd, s.kf, s.templates.size(), s.n / ks, errors_text(e, "  "),
                     s.definition, e.eq3 ? "satisfied" : "NOT satisfied",
                     s.fidelity ? "  " + fidelity_text(*s.fidelity) : "");
}

}  // namespace voussoir
