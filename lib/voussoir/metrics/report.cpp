#include "voussoir/metrics/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <vector>

#include "voussoir/metrics/detail/error_json.h"

namespace voussoir {

std::string metrics_to_json(const Metrics& m, const std::vector<std::string>& element_names) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["definition"] = std::string(to_string(m.definition));
  j["element_count"] = m.element_count;
  j["contact_count"] = m.contact_count;
  j["base_edge_count"] = m.base_edge_count;
  j["mean_element_volume"] = m.mean_element_volume;
  j["summary"] = detail::error_json(m.errors, false);
  j["thresholds"] = detail::thresholds_json(m.thresholds);
  j["pass"] = detail::threshold_check_json(m.pass);
  ordered_json contacts = ordered_json::array();
  for (const ContactMetrics& c : m.contacts)
    contacts.push_back({{"base_edge", c.base_edge},
                        {"elements", {c.element[0], c.element[1]}},
                        {"components", {c.component[0], c.component[1]}},
                        {"faces", {c.face[0], c.face[1]}},
                        {"position", {c.position.x, c.position.y, c.position.z}},
                        {"C_deg", c.contact_deg},
                        {"G", c.gap},
                        {"O", c.overlap}});
  j["refined_contacts"] = m.refined_contacts;
  j["exact_contacts"] = m.exact_contacts;
  if (m.solid_elements > 0) j["solid_elements"] = m.solid_elements;  // as before, when none
  if (m.solid_elements > 0) j["nef_elements"] = m.nef_elements;
  j["contacts"] = std::move(contacts);
  if (!element_names.empty()) j["element_names"] = element_names;
  return j.dump(1) + "\n";
}

std::string contacts_to_csv(const Metrics& m) {
  std::string out =
      "base_edge,element_i,element_j,contact_deg,gap,overlap,component_i,component_j,face_i,"
      "face_j,x,y,z\n";
  for (const ContactMetrics& c : m.contacts)
    out +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", c.base_edge, c.element[0],
                    c.element[1], c.contact_deg, c.gap, c.overlap, c.component[0], c.component[1],
                    c.face[0], c.face[1], c.position.x, c.position.y, c.position.z);
  return out;
}

std::string worst_contacts_table(const Metrics& m, int n,
                                 const std::vector<std::string>& element_names) {
  auto named = [&](int e) {
    return e >= 0 && e < static_cast<int>(element_names.size())
               ? fmt::format(" '{}'", element_names[e])
               : std::string();
  };
  struct Column {
    const char* name;
    double ContactMetrics::*value;
    const char* unit;
  };
  std::string s;
  for (const Column& col : {Column{"contact", &ContactMetrics::contact_deg, "°"},
                            Column{"gap", &ContactMetrics::gap, " of V̄"},
                            Column{"overlap", &ContactMetrics::overlap, " of V̄"}}) {
    std::vector<const ContactMetrics*> order;
    for (const ContactMetrics& c : m.contacts) order.push_back(&c);
    // Largest first; ties in contact order, so that the list is the same on every machine.
    std::stable_sort(order.begin(), order.end(),
                     [&](const auto* a, const auto* b) { return a->*col.value > b->*col.value; });
    order.resize(std::min<std::size_t>(order.size(), static_cast<std::size_t>(std::max(n, 0))));
    s += fmt::format(
        "  worst {} errors (elements 0-based as in the JSON; file components from 1):{}\n",
        col.name, order.empty() ? " none, there are no contacts" : "");
    for (const ContactMetrics* c : order)
      s += fmt::format(
          "    {:.6g}{}  elements {}{} and {}{} (file components {} and {}, faces {} and {}){} "
          "at ({:.6g}, {:.6g}, {:.6g})\n",
          c->*col.value, col.unit, c->element[0], named(c->element[0]), c->element[1],
          named(c->element[1]), c->component[0] + 1, c->component[1] + 1, c->face[0], c->face[1],
          c->base_edge >= 0 ? fmt::format(", base edge {}", c->base_edge) : std::string(),
          c->position.x, c->position.y, c->position.z);
  }
  return s;
}

std::string metrics_table(const Metrics& m) {
  const Thresholds& t = m.thresholds;
  auto verdict = [](bool a, bool b) { return a && b ? "pass" : (a || b ? "FAIL (one)" : "FAIL"); };
  std::string s;
  s += fmt::format(
      "{} metrics: {} elements, {} contacts ({} base edges), mean element volume {:.6g}\n",
      to_string(m.definition), m.element_count, m.contact_count, m.base_edge_count,
      m.mean_element_volume);
  s += fmt::format("  {:<16} {:>12} {:>12}   {:>16}   {}\n", "metric", "average", "max",
                   "threshold avg/max", "Eq. 3");
  for (const ErrorQuantity& q : kErrorQuantities) {
    const ErrorDefinition &a = error_definition(q.average), &b = error_definition(q.largest);
    s += fmt::format("  {:<16} {:>12.6g} {:>12.6g}   {:>16}   {}\n",
                     fmt::format("{} ({})", q.name, q.unit), m.errors.*a.value, m.errors.*b.value,
                     fmt::format("{:g} / {:g}", t.*a.threshold, t.*b.threshold),
                     verdict(m.pass.*a.pass, m.pass.*b.pass));
  }
  s += fmt::format("  Eq. 3: {}\n", m.pass.all() ? "satisfied" : "NOT satisfied");
  if (m.solid_elements > 0)
    s += fmt::format(
        "  {} of the {} elements evaluated as the solids their faces bound ({} as convex "
        "pieces, {} as CGAL Nef polyhedra)\n",
        m.solid_elements, m.element_count, m.solid_elements - m.nef_elements, m.nef_elements);
  return s;
}

std::string errors_text(const ErrorSummary& e, std::string_view separator) {
  std::string out;
  for (const ErrorQuantity& q : kErrorQuantities) {
    if (!out.empty()) out += separator;
    out += fmt::format("{} {:.{}f}/{:.{}f}", q.symbol, e.*error_definition(q.average).value,
                       q.decimals, e.*error_definition(q.largest).value, q.decimals);
  }
  return out;
}

}  // namespace voussoir
