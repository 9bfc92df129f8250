#include "voussoir/metrics/report.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

namespace voussoir {

std::string metrics_to_json(const Metrics& m) {
  using nlohmann::ordered_json;
  const Thresholds& t = m.thresholds;
  ordered_json j;
  j["definition"] = std::string(to_string(m.definition));
  j["element_count"] = m.element_count;
  j["contact_count"] = m.contact_count;
  j["base_edge_count"] = m.base_edge_count;
  j["mean_element_volume"] = m.mean_element_volume;
  j["summary"] = {{"C_avg_deg", m.c_avg}, {"C_max_deg", m.c_max}, {"G_avg", m.g_avg},
                  {"G_max", m.g_max},     {"O_avg", m.o_avg},     {"O_max", m.o_max}};
  j["thresholds"] = {{"C_avg_deg", t.c_avg}, {"C_max_deg", t.c_max}, {"G_avg", t.g_avg},
                     {"G_max", t.g_max},     {"O_avg", t.o_avg},     {"O_max", t.o_max}};
  j["pass"] = {{"C_avg_deg", m.pass.c_avg}, {"C_max_deg", m.pass.c_max}, {"G_avg", m.pass.g_avg},
               {"G_max", m.pass.g_max},     {"O_avg", m.pass.o_avg},     {"O_max", m.pass.o_max},
               {"eq3", m.pass.all()}};
  ordered_json contacts = ordered_json::array();
  for (const ContactMetrics& c : m.contacts)
    contacts.push_back({{"base_edge", c.base_edge},
                        {"elements", {c.element[0], c.element[1]}},
                        {"C_deg", c.contact_deg},
                        {"G", c.gap},
                        {"O", c.overlap}});
  j["refined_contacts"] = m.refined_contacts;
  j["exact_contacts"] = m.exact_contacts;
  j["contacts"] = std::move(contacts);
  return j.dump(1) + "\n";
}

std::string contacts_to_csv(const Metrics& m) {
  std::string out = "base_edge,element_i,element_j,contact_deg,gap,overlap\n";
  for (const ContactMetrics& c : m.contacts)
    out += fmt::format("{},{},{},{},{},{}\n", c.base_edge, c.element[0], c.element[1],
                       c.contact_deg, c.gap, c.overlap);
  return out;
}

std::string metrics_table(const Metrics& m) {
  const Thresholds& t = m.thresholds;
  auto verdict = [](bool a, bool b) { return a && b ? "pass" : (a || b ? "FAIL (one)" : "FAIL"); };
  std::string s;
  s += fmt::format("{} metrics: {} elements, {} contacts ({} base edges), mean element volume {:.6g}\n",
                   to_string(m.definition), m.element_count, m.contact_count, m.base_edge_count,
                   m.mean_element_volume);
  s += fmt::format("  {:<16} {:>12} {:>12}   {:>16}   {}\n", "metric", "average", "max",
                   "threshold avg/max", "Eq. 3");
  s += fmt::format("  {:<16} {:>12.6g} {:>12.6g}   {:>16}   {}\n", "contact (deg)", m.c_avg,
                   m.c_max, fmt::format("{:g} / {:g}", t.c_avg, t.c_max),
                   verdict(m.pass.c_avg, m.pass.c_max));
  s += fmt::format("  {:<16} {:>12.6g} {:>12.6g}   {:>16}   {}\n", "gap (/V)", m.g_avg, m.g_max,
                   fmt::format("{:g} / {:g}", t.g_avg, t.g_max), verdict(m.pass.g_avg, m.pass.g_max));
  s += fmt::format("  {:<16} {:>12.6g} {:>12.6g}   {:>16}   {}\n", "overlap (/V)", m.o_avg,
                   m.o_max, fmt::format("{:g} / {:g}", t.o_avg, t.o_max),
                   verdict(m.pass.o_avg, m.pass.o_max));
  s += fmt::format("  Eq. 3: {}\n", m.pass.all() ? "satisfied" : "NOT satisfied");
  return s;
}

}  // namespace voussoir
