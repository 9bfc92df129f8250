#include "voussoir/export/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "voussoir/export/detail/web_sources.h"
#include "voussoir/export/gltf.h"
#include "voussoir/io/atomic_file.h"
#include "voussoir/io/obj.h"
#include "voussoir/mesh/polygon.h"

namespace voussoir {

namespace {

using nlohmann::ordered_json;

/// A template's flat-shaded triangles (every face fanned from its first corner).
ordered_json template_json(const TemplateShape& t) {
  ordered_json pos = ordered_json::array(), nrm = ordered_json::array();
  for (const auto& face : t.mesh.faces) {
    const std::vector<Vec3> loop = face_points(t.mesh, face);
    const Vec3 n = normalized(newell_normal(loop));
    for (std::size_t k = 1; k + 1 < loop.size(); ++k)
      for (const Vec3& p : {loop[0], loop[k], loop[k + 1]}) {
        pos.insert(pos.end(), {p.x, p.y, p.z});
        nrm.insert(nrm.end(), {n.x, n.y, n.z});
      }
  }
  return {{"id", t.id}, {"count", t.count}, {"positions", pos}, {"normals", nrm}};
}

/// analysis.json of a build directory (written by `run` or `analyze`); null without one.
nlohmann::json read_analysis(const std::filesystem::path& dir) {
  std::ifstream in(dir / "analysis.json");
  if (!in) return nullptr;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_discarded() || !j.is_object() ? nlohmann::json(nullptr) : j;
}

/// Per element, from the analysis's assembly sequence: the step that places it (from 1; 0 for
/// a support) and the steps at which it is on falsework. `steps` is 0 without a sequence.
struct ElementCourses {
  int steps = 0;
  std::vector<int> step;
  std::vector<std::vector<int>> falsework;
};

/// (A hand-edited analysis.json: what is not a list of element numbers is skipped.)
ElementCourses element_courses(const nlohmann::json& analysis, std::size_t n) {
  ElementCourses c;
  if (!analysis.is_object() || !analysis.contains("sequence")) return c;
  const nlohmann::json& sequence = analysis["sequence"];
  if (!sequence.is_object() || !sequence.contains("steps") || !sequence["steps"].is_array())
    return c;
  const nlohmann::json& steps = sequence["steps"];
  c.steps = static_cast<int>(steps.size());
  c.step.assign(n, 0);
  c.falsework.resize(n);
  const auto elements = [n](const nlohmann::json& step, const char* key) {
    std::vector<std::size_t> out;
    if (step.is_object() && step.contains(key) && step[key].is_array())
      for (const auto& v : step[key])
        if (v.is_number_unsigned() && v.get<std::size_t>() < n) out.push_back(v.get<std::size_t>());
    return out;
  };
  for (int k = 0; k < c.steps; ++k) {
    for (std::size_t e : elements(steps[k], "placed")) c.step[e] = k + 1;
    for (std::size_t e : elements(steps[k], "falsework")) c.falsework[e].push_back(k + 1);
  }
  return c;
}

/// Per element, from the analysis: when it stands, the largest eccentricity ratio of its
/// interfaces in the reported (most central) state; when it does not, the tension and friction
/// beyond μ its interfaces need (N, from `failure`). Empty without an analysis.
struct ElementEquilibrium {
  bool stands = true;
  std::vector<double> value;
  double most = 0;  ///< the largest value
};

ElementEquilibrium element_equilibrium(const nlohmann::json& analysis, std::size_t n) {
  ElementEquilibrium q;
  if (!analysis.is_object() || !analysis.contains("stands") || !analysis["stands"].is_boolean())
    return q;
  q.stands = analysis["stands"].get<bool>();
  const char* list = q.stands ? "resultants" : "failure";
  if (!analysis.contains(list)) return q;
  const nlohmann::json& rows =
      q.stands ? analysis[list] : analysis[list].value("interfaces", nlohmann::json());
  if (!rows.is_array()) return q;
  q.value.assign(n, 0);
  for (const auto& r : rows) {
    if (!r.is_object() || !r.contains("elements") || !r["elements"].is_array()) continue;
    const double v = q.stands ? r.value("eccentricity_ratio", 0.0)
                              : r.value("tension", 0.0) + r.value("friction_excess", 0.0);
    for (const auto& e : r["elements"])
      if (e.is_number_unsigned() && e.get<std::size_t>() < n)
        q.value[e.get<std::size_t>()] = std::max(q.value[e.get<std::size_t>()], v);
  }
  for (double v : q.value) q.most = std::max(q.most, v);
  return q;
}

/// An element's colour by equilibrium: its eccentricity ratio on the error scale (1 = a
/// hinge), or where it fails its need over the largest need, from the scale's middle (a
/// little) to its failing colour (the most); no need at its start.
Rgb equilibrium_colour(const ElementEquilibrium& q, double v) {
  if (q.stands) return error_colour(std::min(v, 0.999));
  if (!(v > 0) || !(q.most > 0)) return error_colour(0);
  return v >= q.most ? error_colour(1.0) : error_colour(0.5 + 0.5 * v / q.most);
}

/// The grey of supports when the view is coloured by assembly step.
constexpr Rgb kSupportGrey = {0xBB, 0xBB, 0xBB};

/// The distance bound the colour by distance is scaled to, in h: run.json's, else `run`'s
/// default.
double distance_scale(const std::filesystem::path& dir) {
  std::ifstream in(dir / "run.json");
  if (in) {
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.contains("max_surface_distance_h") &&
        j["max_surface_distance_h"].is_number() && j["max_surface_distance_h"].get<double>() > 0)
      return j["max_surface_distance_h"].get<double>();
  }
  return 0.5;
}

ordered_json view_data(const ShellFiles& s, const ElementCourses& courses,
                       const ElementEquilibrium& equilibrium, double scale) {
  ordered_json templates = ordered_json::array(), elements = ordered_json::array(),
               contacts = ordered_json::array();
  for (const TemplateShape& t : s.templates) templates.push_back(template_json(t));
  for (const PlacedElement& e : s.elements) {
    ordered_json j = {{"element", e.element},
                      {"template", e.template_id},
                      {"transform", e.transform},
                      {"worst_ratio", s.worst_ratio[e.element]},
                      {"template_colour", hex(template_colour(e.template_id))},
                      {"error_colour", hex(error_colour(s.worst_ratio[e.element]))}};
    if (s.fidelity) {
      const double d = s.fidelity->face_distance[e.element];
      j["distance"] = d;
      j["distance_colour"] = hex(error_colour(d / scale));
    }
    if (courses.steps > 0) {
      const int step = courses.step[e.element];
      j["course"] = step;
      j["course_colour"] =
          hex(step > 0 ? sequential_colour(step - 1, courses.steps) : kSupportGrey);
      j["falsework_steps"] = courses.falsework[e.element];
    }
    if (!equilibrium.value.empty()) {
      const double v = equilibrium.value[e.element];
      j[equilibrium.stands ? "eccentricity" : "failure"] = v;
      j["equilibrium_colour"] = hex(equilibrium_colour(equilibrium, v));
    }
    elements.push_back(std::move(j));
  }
  for (const ContactMetrics& c : s.contacts)
    contacts.push_back(
        {{"elements", c.element}, {"C", c.contact_deg}, {"G", c.gap}, {"O", c.overlap}});
  return {{"templates", templates}, {"elements", elements}, {"contacts", contacts}};
}

double quantile(const std::vector<double>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(at);
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (at - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

/// One panel at x0: the box of `values` on an axis from 0 to a little above the data and the
/// average threshold, the thresholds as dashed lines (the maximum noted when above the axis).
std::string box_panel(const std::string& title, const std::vector<double>& values, double avg_t,
                      double max_t, double x0) {
  const BoxStats b = box_stats(values);
  const double data_top = b.outliers.empty() ? b.high : std::max(b.high, b.outliers.back());
  const double top = std::max(data_top, avg_t) * 1.15;
  const double h = 220, y0 = 40, axis = x0 + 45, cx = x0 + 95;
  const auto y = [&](double v) { return y0 + h - h * v / top; };
  std::string s = fmt::format(
      "<g><text x='{0:.1f}' y='16' text-anchor='middle' font-weight='bold'>{1}</text>"
      "<line x1='{2:.1f}' y1='{3:.1f}' x2='{2:.1f}' y2='{4:.1f}' stroke='#444'/>"
      "<text x='{5:.1f}' y='{3:.1f}' text-anchor='end' font-size='10'>0</text>"
      "<text x='{5:.1f}' y='{6:.1f}' text-anchor='end' font-size='10'>{7:.3g}</text>",
      cx, title, axis, y(0), y0, axis - 3, y0 + 8, top);
  for (const auto& [v, name] : {std::pair{avg_t, "avg"}, std::pair{max_t, "max"}}) {
    if (v > top) {
      s += fmt::format(
          "<text x='{:.1f}' y='{:.1f}' font-size='10' fill='#cc3311'>{} {:g} "
          "(above)</text>",
          cx + 25, y0 + 10, name, v);
      continue;
    }
    s += fmt::format(
        "<line x1='{0:.1f}' y1='{1:.2f}' x2='{2:.1f}' y2='{1:.2f}' stroke='#cc3311' "
        "stroke-dasharray='4 3'/><text x='{2:.1f}' y='{3:.2f}' font-size='10' "
        "fill='#cc3311'>{4} {5:g}</text>",
        axis, y(v), cx + 25, y(v) - 2, name, v);
  }
  if (values.empty()) return s + "</g>";
  s += fmt::format(
      "<line x1='{0:.1f}' y1='{1:.2f}' x2='{0:.1f}' y2='{2:.2f}' stroke='#333'/>"
      "<line x1='{0:.1f}' y1='{3:.2f}' x2='{0:.1f}' y2='{4:.2f}' stroke='#333'/>"
      "<rect x='{5:.1f}' y='{3:.2f}' width='40' height='{6:.2f}' fill='#88ccee' stroke='#333'/>"
      "<line x1='{5:.1f}' y1='{7:.2f}' x2='{8:.1f}' y2='{7:.2f}' stroke='#333' "
      "stroke-width='2'/>",
      cx, y(b.low), y(b.q1), y(b.q3), y(b.high), cx - 20, y(b.q1) - y(b.q3), y(b.median), cx + 20);
  for (double o : b.outliers)
    s += fmt::format("<circle cx='{:.1f}' cy='{:.2f}' r='2' fill='none' stroke='#333'/>", cx, y(o));
  return s + fmt::format(
                 "<text x='{:.1f}' y='{:.1f}' text-anchor='middle' font-size='10'>{} "
                 "contacts</text></g>",
                 cx, y0 + h + 16, values.size());
}

std::string thresholds_table(const ShellFiles& s) {
  const ErrorSummary& e = s.errors;
  const Thresholds& t = s.thresholds;
  const ThresholdCheck p = check_thresholds(e, t);
  const auto row = [](const std::string& name, double avg, double max, double ta, double tm,
                      bool pa, bool pm) {
    return fmt::format(
        "<tr><td>{}</td><td>{:.6g}</td><td>{:.6g}</td><td>{:g} / {:g}</td><td class='{}'>{}</td>"
        "</tr>",
        name, avg, max, ta, tm, pa && pm ? "pass" : "fail",
        pa && pm ? "pass" : (pa || pm ? "FAIL (one)" : "FAIL"));
  };
  std::string rows;
  for (const ErrorQuantity& q : kErrorQuantities) {
    const ErrorDefinition &a = error_definition(q.average), &b = error_definition(q.largest);
    rows += row(fmt::format("{} {} ({})", q.name, q.symbol, q.html_unit), e.*a.value, e.*b.value,
                t.*a.threshold, t.*b.threshold, p.*a.pass, p.*b.pass);
  }
  return "<table><tr><th>metric</th><th>average</th><th>max</th><th>threshold avg / max</th>"
         "<th>Eq. 3</th></tr>" +
         rows + "</table>";
}

/// Text with &, < and > escaped for HTML (by hand: a three-character replacement).
std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') {
      out += "&amp;";
    } else if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else {
      out += c;
    }
  }
  return out;
}

/// `run`'s attempts (run.json), one row each; "" when the directory has no run.json.
std::string attempts_table(const std::filesystem::path& dir) {
  std::ifstream in(dir / "run.json");
  if (!in) return "";
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("attempts") || j["attempts"].empty()) return "";
  // Every field but times, which stay in run.json (results and times are kept apart).
  const auto shown = [](const std::string& key) {
    return key.find("seconds") == std::string::npos;
  };
  // Columns: every key of any attempt, in order of first appearance (an attempt that could
  // not be built has only K_E, K_D and its failure).
  std::vector<std::string> keys;
  for (const auto& a : j["attempts"])
    for (const auto& [key, value] : a.items())
      if (shown(key) && std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  std::string s = "<h2>Attempts of <code>voussoir run</code></h2><table><tr>";
  for (const std::string& key : keys) s += fmt::format("<th>{}</th>", key);
  s += "</tr>";
  for (const auto& a : j["attempts"]) {
    s += "<tr>";
    for (const std::string& key : keys) {
      if (!a.contains(key)) {
        s += "<td></td>";
        continue;
      }
      const auto& value = a[key];
      s += value.is_number_float() ? fmt::format("<td>{:.4g}</td>", value.get<double>())
           : value.is_string() ? fmt::format("<td>{}</td>", html_escape(value.get<std::string>()))
                               : fmt::format("<td>{}</td>", value.dump());
    }
    s += "</tr>";
  }
  return s + "</table>";
}

/// Where a structure that does not stand fails (analysis.json's `failure`): its interfaces that
/// need tension or friction beyond μ, the most first (at most 20); "" without.
std::string failure_table(const nlohmann::json& j) {
  if (!j.contains("failure") || !j["failure"].is_object()) return "";
  const auto& f = j["failure"];
  const auto& rows = f.value("interfaces", nlohmann::json::array());
  std::string s = fmt::format(
      "<p>Where it fails (colour by <i>where it fails</i> above): the least tension and friction "
      "beyond μ that would hold it, {:.4g} kN and {:.4g} kN in all, at {} interfaces.</p>",
      f.value("tension", 0.0) / 1000, f.value("friction_excess", 0.0) / 1000, rows.size());
  s += "<table><tr><th>elements</th><th>tension (kN)</th><th>friction beyond μ (kN)</th></tr>";
  for (std::size_t k = 0; k < rows.size() && k < 20; ++k) {
    const auto& r = rows[k];
    if (!r.is_object() || !r.contains("elements") || r["elements"].size() != 2) continue;
    s += fmt::format("<tr><td>{} and {}</td><td>{:.4g}</td><td>{:.4g}</td></tr>",
                     r["elements"][0].dump(), r["elements"][1].dump(),
                     r.value("tension", 0.0) / 1000, r.value("friction_excess", 0.0) / 1000);
  }
  return s + "</table>";
}

/// The equilibrium of M' (analysis.json of `run` or `analyze`): the verdict, the load factors
/// and the assembly sequence; "" without one.
std::string equilibrium_section(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("stands")) return "";
  const auto& o = j["options"];
  std::string s = fmt::format(
      "<h2>Will it stand</h2><p>Rigid-block equilibrium under self-weight ({} kg/m³, friction "
      "μ {}, {}-sided friction pyramids) with {} supports ({}) and {} interfaces: <b>{}</b>.",
      o["density"].get<double>(), o["friction"].get<double>(), o["cone_sides"].get<int>(),
      j["supports"].size(), html_escape(o["supports"].get<std::string>()),
      j["interfaces"].get<int>(),
      j["stands"].get<bool>() ? "it stands"
                              : "it does not stand (no compressive equilibrium within the "
                                "friction cones)");
  if (j["load_factor"].is_object()) {
    const auto& f = j["load_factor"];
    s += fmt::format(
        " It carries a horizontal load of {:.4g} times its weight in its weakest "
        "direction ({}; +x {:.4g}, -x {:.4g}, +y {:.4g}, -y {:.4g}).",
        f["least"].get<double>(), f["direction"].get<std::string>(), f["+x"].get<double>(),
        f["-x"].get<double>(), f["+y"].get<double>(), f["-y"].get<double>());
  }
  if (j.contains("geometric_safety_factor") && j["geometric_safety_factor"].is_number())
    s += fmt::format(
        " Geometric safety factor (Heyman: how much thinner its joints could be with "
        "the thrust still inside them) {:.4g}.",
        j["geometric_safety_factor"].get<double>());
  if (j.contains("central_margin") && j["central_margin"].is_number())
    s += fmt::format(
        " In its most central state every resultant lies within 1/{0:.4g} of the way "
        "from its interface's centroid to the edge, and every shear within μ/{0:.4g} "
        "of its normal force.",
        j["central_margin"].get<double>());
  s += "</p>" + failure_table(j);
  if (!j.contains("sequence")) return s;
  const auto& q = j["sequence"];
  s += "<h2>Assembly sequence</h2><p>Course by course from the supports; at each step the "
       "structure built so far is checked, and the elements it cannot hold get falsework. ";
  s += q["self_supporting_from"].is_number()
           ? fmt::format("Self-supporting from step {}.</p>", q["self_supporting_from"].get<int>())
           : std::string("It is never self-supporting.</p>");
  s += "<table><tr><th>step</th><th>elements placed</th><th>elements on falsework</th>"
       "<th>falsework force (kN)</th></tr>";
  for (const auto& step : q["steps"])
    s += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.4g}</td></tr>",
                     step["step"].get<int>(), step["placed"].size(), step["falsework"].size(),
                     step["falsework_force"].get<double>() / 1000);
  return s + "</table>";
}

/// Where `run`'s tiling was dropped: its placed tiles in the uv plane (tiling_placed.obj),
/// filled by what became of them (tiling_fate.csv); tiles outside the domain only near it.
/// "" when the directory has no remeshing.
std::string tiling_plan_svg(const std::filesystem::path& dir) {
  std::ifstream fates_in(dir / "tiling_fate.csv");
  if (!fates_in || !std::filesystem::exists(dir / "tiling_placed.obj")) return "";
  const PolyMesh t = read_obj(dir / "tiling_placed.obj").mesh;
  std::vector<std::string> fate;
  std::string line;
  std::getline(fates_in, line);  // header
  while (std::getline(fates_in, line)) fate.push_back(line.substr(line.find(',') + 1));
  if (fate.size() != t.faces.size()) return "";
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (std::size_t f = 0; f < t.faces.size(); ++f)
    if (fate[f] != "outside")
      for (int v : t.faces[f])
        x0 = std::min(x0, t.vertices[v].x), x1 = std::max(x1, t.vertices[v].x),
        y0 = std::min(y0, t.vertices[v].y), y1 = std::max(y1, t.vertices[v].y);
  if (!(x1 > x0 && y1 > y0)) return "";
  const double pad = 0.04 * std::max(x1 - x0, y1 - y0), w = 520;
  x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
  const double k = w / (x1 - x0), h = k * (y1 - y0);
  const std::map<std::string, std::pair<const char*, const char*>> style = {
      {"kept", {"#dddddd", "#999999"}},
      {"outside", {"none", "#dddddd"}},
      {"over_hole", {"#ee7733", "#999999"}},
      {"disconnected", {"#cc3311", "#999999"}}};
  std::map<std::string, int> count;
  std::string s =
      fmt::format("<svg xmlns='http://www.w3.org/2000/svg' width='{:.0f}' height='{:.0f}'>", w, h);
  for (std::size_t f = 0; f < t.faces.size(); ++f) {
    ++count[fate[f]];
    const auto st = style.find(fate[f]);
    if (st == style.end()) continue;
    std::string pts;
    bool near = false;
    for (int v : t.faces[f]) {
      const Vec3 p = t.vertices[v];
      near = near || (p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1);
      pts += fmt::format("{:.1f},{:.1f} ", k * (p.x - x0), k * (y1 - p.y));
    }
    if (near)
      s += fmt::format("<polygon points='{}' fill='{}' stroke='{}' stroke-width='0.5'/>", pts,
                       st->second.first, st->second.second);
  }
  std::string legend;
  for (const auto& [name, colours] : style)
    legend += fmt::format(
        "<span class='swatch' style='background:{};border:1px solid #999'>"
        "</span>{} {} ",
        colours.first == std::string("none") ? "#ffffff" : colours.first, count[name],
        name == "over_hole" ? "over a hole" : name);
  return "<h2>Where the tiling was kept and dropped</h2><p>The placed tiling in the surface's "
         "parameter domain (tiling_placed.obj): " +
         legend + "</p>" + s + "</svg>";
}

/// The legend of the colour by equilibrium ("" without it).
std::string equilibrium_legend(const ElementEquilibrium& q) {
  if (q.value.empty()) return "";
  std::string t = "<div data-legend='equilibrium' hidden>";
  if (q.stands) {
    t += "the largest eccentricity ratio of the element's interfaces in the most central state "
         "(the resultant's distance from the interface's centroid over the distance to its edge; "
         "1 is a hinge): ";
    for (int k = 0; k < 8; ++k)
      t += fmt::format("<span class='swatch' style='background:{}'></span>{:.3g}–{:.3g} ",
                       hex(error_colour(k / 8.0)), k / 8.0, (k + 1) / 8.0);
    return t + "</div>";
  }
  return t + fmt::format(
                 "where it fails: the tension and friction beyond μ that the element's "
                 "interfaces need in the least-infeasible state: "
                 "<span class='swatch' style='background:{}'></span>none "
                 "<span class='swatch' style='background:{}'></span>a little "
                 "<span class='swatch' style='background:{}'></span>the most ({:.4g} kN)</div>",
                 hex(error_colour(0)), hex(error_colour(0.5)), hex(error_colour(1.0)),
                 q.most / 1000);
}

std::string legends(const ShellFiles& s, const ElementCourses& courses, double scale) {
  std::string t = "<div data-legend='template'>";
  for (const TemplateShape& x : s.templates)
    t += fmt::format("<span class='swatch' style='background:{}'></span>template {} ({}) ",
                     hex(template_colour(x.id)), x.id + 1, x.count);
  if (static_cast<int>(s.templates.size()) > template_palette_size())
    t += fmt::format("<br>(colours repeat after {} templates)", template_palette_size());
  t += "</div><div data-legend='error' hidden>worst contact of the element, as a fraction of "
       "its Eq. 3 maximum (C/C_max, G/G_max, O/O_max): ";
  for (int k = 0; k < 8; ++k)
    t += fmt::format("<span class='swatch' style='background:{}'></span>{:.3g}–{:.3g} ",
                     hex(error_colour(k / 8.0)), k / 8.0, (k + 1) / 8.0);
  t += fmt::format("<span class='swatch' style='background:{}'></span>≥ 1 (fails)</div>",
                   hex(error_colour(1.0)));
  if (s.fidelity) {
    t += "<div data-legend='distance' hidden>largest distance of the element's base-face corners "
         "to the surface, in mean edge lengths h: ";
    for (int k = 0; k < 8; ++k)
      t += fmt::format("<span class='swatch' style='background:{}'></span>{:.3g}–{:.3g} ",
                       hex(error_colour(k / 8.0)), scale * k / 8.0, scale * (k + 1) / 8.0);
    t += fmt::format(
        "<span class='swatch' style='background:{}'></span>≥ {:g} (beyond the bound)</div>",
        hex(error_colour(1.0)), scale);
  }
  if (courses.steps == 0) return t;
  t += "<div data-legend='course' hidden>the assembly step that places the element (see "
       "Assembly sequence below; hover an element for its falsework): ";
  for (int k = 0; k < courses.steps; ++k)
    t += fmt::format("<span class='swatch' style='background:{}'></span>{} ",
                     hex(sequential_colour(k, courses.steps)), k + 1);
  return t + fmt::format("<span class='swatch' style='background:{}'></span>support</div>",
                         hex(kSupportGrey));
}

constexpr const char* kStyle =
    "body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;max-width:1200px}"
    "code,.line{font-family:ui-monospace,monospace}.line{background:#f4f4f4;padding:.5em}"
    "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;"
    "text-align:right}.pass{color:#117733}.fail{color:#cc3311;font-weight:bold}"
    "#view{position:relative;width:100%;height:560px;border:1px solid #ccc}"
    "#tip{position:absolute;background:#fff;border:1px solid #888;padding:6px;font-size:12px;"
    "pointer-events:none}.swatch{display:inline-block;width:12px;height:12px;margin:0 3px 0 8px;"
    "vertical-align:middle}";

// Records errors, so that a test (and a user) can see the page ran cleanly.
constexpr const char* kErrorHooks =
    "<script>document.body.dataset.errors='0';const voussoirError=(m)=>{const d=document.body."
    "dataset;d.errors=String(Number(d.errors)+1);d.lastError=String(m);};"
    "window.addEventListener('error',(e)=>voussoirError(e.message));window.addEventListener("
    "'unhandledrejection',(e)=>voussoirError(e.reason));for(const k of['error','warn']){const "
    "f=console[k];console[k]=(...a)=>{voussoirError(a.join(' '));f.apply(console,a);};}"
    "</script>";

}  // namespace

bool report_available() { return !detail::three_module_source().empty(); }

BoxStats box_stats(std::vector<double> v) {
  BoxStats b;
  if (v.empty()) return b;
  std::sort(v.begin(), v.end());
  b.q1 = quantile(v, 0.25), b.median = quantile(v, 0.5), b.q3 = quantile(v, 0.75);
  const double reach = 1.5 * (b.q3 - b.q1);
  b.low = b.q1, b.high = b.q3;
  for (double x : v) {
    if (x < b.q1 - reach || x > b.q3 + reach) {
      b.outliers.push_back(x);
      continue;
    }
    b.low = std::min(b.low, x), b.high = std::max(b.high, x);
  }
  return b;
}

std::string error_box_plots_svg(const ShellFiles& s) {
  std::string panels;
  for (std::size_t q = 0; q < kErrorQuantities.size(); ++q) {
    const ErrorQuantity& quantity = kErrorQuantities[q];
    std::vector<double> values;
    for (const ContactMetrics& m : s.contacts) values.push_back(m.*kContactErrors[q]);
    panels += box_panel(
        fmt::format("{} {} ({})", quantity.name, quantity.symbol, quantity.html_unit), values,
        s.thresholds.*error_definition(quantity.average).threshold,
        s.thresholds.*error_definition(quantity.largest).threshold, 220 * static_cast<int>(q));
  }
  return "<svg xmlns='http://www.w3.org/2000/svg' width='660' height='290' "
         "font-family='sans-serif' font-size='12'>" +
         panels + "</svg>";
}

namespace {

/// The colourings the 3-D view offers, in the order the report lists them: (value, label).
std::vector<std::pair<std::string, std::string>> colourings(const ShellFiles& s,
                                                            const ElementCourses& courses,
                                                            const ElementEquilibrium& equilibrium) {
  std::vector<std::pair<std::string, std::string>> c = {{"template", "template"},
                                                        {"error", "worst contact error"}};
  if (s.fidelity) c.emplace_back("distance", "distance to the surface");
  if (courses.steps > 0) c.emplace_back("course", "assembly step");
  if (!equilibrium.value.empty())
    c.emplace_back("equilibrium", equilibrium.stands ? "eccentricity" : "where it fails");
  return c;
}

/// The report's radio buttons choosing the colouring (the first checked).
std::string colouring_radios(const std::vector<std::pair<std::string, std::string>>& c) {
  std::string h;
  for (std::size_t k = 0; k < c.size(); ++k)
    h += fmt::format("{}<label><input type='radio' name='colour' value='{}'{}> {}</label>",
                     k ? " " : "", c[k].first, k ? "" : " checked", c[k].second);
  return h;
}

}  // namespace

std::string report_view_json(const ShellFiles& s) {
  const nlohmann::json analysis = read_analysis(s.dir);
  const ElementCourses courses = element_courses(analysis, s.elements.size());
  const ElementEquilibrium equilibrium = element_equilibrium(analysis, s.elements.size());
  const double scale = distance_scale(s.dir);
  ordered_json j = view_data(s, courses, equilibrium, scale);
  j["colourings"] = colourings(s, courses, equilibrium);
  j["legends"] = legends(s, courses, scale) + equilibrium_legend(equilibrium);
  return j.dump();
}

std::string report_html(const ShellFiles& s) {
  if (!report_available())
    throw std::runtime_error(
        "this voussoir was built without three.js (web/node_modules); run scripts/setup, which "
        "installs it with npm, and rebuild");
  const nlohmann::json analysis = read_analysis(s.dir);
  const ElementCourses courses = element_courses(analysis, s.elements.size());
  const ElementEquilibrium equilibrium = element_equilibrium(analysis, s.elements.size());
  const double scale = distance_scale(s.dir);
  std::string h = fmt::format(
      "<!doctype html><html lang='en'><head><meta charset='utf-8'><title>voussoir report: {0}"
      "</title><style>{1}</style></head><body data-ready='no'>{2}<h1>voussoir report: {0}</h1>"
      "<p class='line'>{3}</p>{4}<h2>The shell</h2><p>Drag to turn, scroll to zoom, "
      "right-drag to pan; hover an element for its template and contacts. Colour by {7}"
      "</p>{5}<div id='view'><div id='tip' hidden></div></div>"
      "<h2>Per-contact errors</h2>{6}",
      fmt::format("{} elements, {} templates", s.n, s.templates.size()), kStyle, kErrorHooks,
      table1_line(s), thresholds_table(s),
      legends(s, courses, scale) + equilibrium_legend(equilibrium), error_box_plots_svg(s),
      colouring_radios(colourings(s, courses, equilibrium)));
  h += equilibrium_section(analysis);
  h += tiling_plan_svg(s.dir);
  h += attempts_table(s.dir);
  h += fmt::format(
      "<p><small>Written by voussoir from build.json, templates/ (and analysis.json, run.json) "
      "of a build directory (the "
      "page says nothing of where, so that it is the same wherever it is made). three.js {} (MIT "
      "licence, © three.js authors) is inlined below; the page needs no network.</small></p>",
      detail::three_version());
  h += "<script type='application/json' id='voussoir-data'>" +
       view_data(s, courses, equilibrium, scale).dump() + "</script>";
  h += "<script type='text/plain' id='three-module'>" + detail::three_module_source() +
       "</script><script type='text/plain' id='three-orbit'>" +
       detail::three_orbit_controls_source() + "</script>";
  return h + "<script type='module'>" + detail::report_viewer_source() +
         "</script></body></html>\n";
}

std::filesystem::path write_report(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "report.html";
  write_file_atomically(path, report_html(read_shell_files(dir)));
  return path;
}

}  // namespace voussoir
