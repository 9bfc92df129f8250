#include "voussoir/export/fabrication.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/STL.h>
#include <fmt/format.h>

#include <algorithm>
#include <sstream>
#include <tuple>

#include "voussoir/geometry/dmath.h"
#include "voussoir/io/atomic_file.h"
#include "voussoir/io/obj.h"
#include "voussoir/mesh/polygon.h"

namespace voussoir {

namespace {

using Point = CGAL::Epick::Point_3;

PolyMesh scaled(PolyMesh m, double s) {
  for (Vec3& v : m.vertices) v = s * v;
  return m;
}

/// The template as a binary STL: every face fanned from its first corner.
std::string stl_bytes(const PolyMesh& m) {
  std::vector<Point> points;
  for (const Vec3& v : m.vertices) points.emplace_back(v.x, v.y, v.z);
  std::vector<std::array<std::size_t, 3>> triangles;
  for (const auto& f : m.faces)
    for (std::size_t k = 1; k + 1 < f.size(); ++k)
      triangles.push_back({std::size_t(f[0]), std::size_t(f[k]), std::size_t(f[k + 1])});
  std::ostringstream out(std::ios::binary);
  CGAL::IO::set_binary_mode(out);
  if (!CGAL::IO::write_STL(out, points, triangles))
    throw std::runtime_error("CGAL could not write an STL file");
  return out.str();
}

/// The interior angle between two faces from their outward normals, in degrees.
double interior_angle_deg(Vec3 a, Vec3 b) {
  const double c = std::clamp(dot(normalized(a), normalized(b)), -1.0, 1.0);
  return 180.0 - dmath::acos(c) * 180.0 / 3.14159265358979323846;
}

TemplateSheetRow sheet_row(const TemplateShape& t, const FabricationUnits& units) {
  const PolyMesh m = scaled(t.mesh, units.scale());
  TemplateSheetRow row;
  row.id = t.id, row.count = t.count;
  row.volume = t.volume * units.scale() * units.scale() * units.scale();
  std::tie(row.lo, row.hi) = bounding_box(m.vertices);
  std::vector<Vec3> normals;
  int bottom = 0, top = 0;
  for (const auto& f : m.faces) {
    normals.push_back(newell_normal(face_points(m, f)));
    const int i = static_cast<int>(normals.size()) - 1;
    if (normalized(normals[i]).z < normalized(normals[bottom]).z) bottom = i;
    if (normalized(normals[i]).z > normalized(normals[top]).z) top = i;
  }
  for (int i = 0; i < static_cast<int>(normals.size()); ++i)
    if (i != bottom && i != top)
      row.side_angles_deg.push_back(interior_angle_deg(normals[i], normals[bottom]));
  return row;
}

std::string angles_text(const std::vector<double>& a, const char* separator) {
  std::string s;
  for (double x : a) s += fmt::format("{}{:.3f}", s.empty() ? "" : separator, x);
  return s;
}

std::string sheet_csv(const std::vector<TemplateSheetRow>& rows) {
  std::string s =
      "template,count,size_x,size_y,size_z,volume,min_x,min_y,min_z,max_x,max_y,max_z,"
      "side_angles_deg\n";
  for (const TemplateSheetRow& r : rows) {
    const Vec3 d = r.hi - r.lo;
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.id + 1, r.count, d.x, d.y, d.z,
                     r.volume, r.lo.x, r.lo.y, r.lo.z, r.hi.x, r.hi.y, r.hi.z,
                     angles_text(r.side_angles_deg, ";"));
  }
  return s;
}

std::string sheet_markdown(const ShellFiles& shell, const std::vector<TemplateSheetRow>& rows,
                           const FabricationUnits& units) {
  std::string s = fmt::format(
      "# Fabrication sheet\n\n{}\n\nLengths in {}; sizes are the template's bounding box in its "
      "own frame (caps normal to z); side angles are between each side face and the bottom "
      "cap.\n\n| template | count | size x × y × z | volume | side angles (°) | files |\n"
      "|---:|---:|---|---:|---|---|\n",
      table1_line(shell), units.name());
  for (const TemplateSheetRow& r : rows) {
    const Vec3 d = r.hi - r.lo;
    s += fmt::format(
        "| {0} | {1} | {2:.4g} × {3:.4g} × {4:.4g} | {5:.4g} | {6} | "
        "templates/template_{0:03}.stl, .obj |\n",
        r.id + 1, r.count, d.x, d.y, d.z, r.volume, angles_text(r.side_angles_deg, ", "));
  }
  return s;
}

std::string placements_csv(const ShellFiles& shell, const FabricationUnits& units) {
  std::string s = "element,template";
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) s += fmt::format(",m{}{}", r, c);
  s += "\n";
  for (const PlacedElement& e : shell.elements) {
    s += fmt::format("{},{}", e.element, e.template_id + 1);
    for (int k = 0; k < 16; ++k)
      s += fmt::format(",{}",
                       k % 4 == 3 && k < 12 ? e.transform[k] * units.scale() : e.transform[k]);
    s += "\n";
  }
  return s;
}

}  // namespace

std::vector<TemplateSheetRow> fabrication_sheet(const ShellFiles& shell,
                                                const FabricationUnits& units) {
  std::vector<TemplateSheetRow> rows;
  for (const TemplateShape& t : shell.templates) rows.push_back(sheet_row(t, units));
  return rows;
}

std::vector<std::filesystem::path> write_fabrication(const ShellFiles& shell,
                                                     const std::filesystem::path& out,
                                                     const FabricationUnits& units) {
  std::vector<std::filesystem::path> written;
  std::filesystem::create_directories(out / "templates");
  for (const TemplateShape& t : shell.templates) {
    const PolyMesh m = scaled(t.mesh, units.scale());
    const auto stem = out / "templates" / fmt::format("template_{:03}", t.id + 1);
    write_file_atomically(stem.string() + ".stl", stl_bytes(m));
    ObjWriteOptions o;
    o.comments = {fmt::format("voussoir export: template {} ({} elements), {}", t.id + 1, t.count,
                              units.name())};
    write_obj(stem.string() + ".obj", m, o);
    written.push_back(stem.string() + ".stl");
    written.push_back(stem.string() + ".obj");
  }
  const auto rows = fabrication_sheet(shell, units);
  const std::vector<std::pair<std::string, std::string>> files = {
      {"fabrication_sheet.csv", sheet_csv(rows)},
      {"fabrication_sheet.md", sheet_markdown(shell, rows, units)},
      {"placements.csv", placements_csv(shell, units)}};
  for (const auto& [name, text] : files) {
    write_file_atomically(out / name, text);
    written.push_back(out / name);
  }
  return written;
}

}  // namespace voussoir
