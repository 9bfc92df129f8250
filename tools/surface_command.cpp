// `voussoir surface`: write a procedural guiding surface (dome, vault, saddle) as a triangle OBJ.
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <map>
#include <memory>

#include "commands.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/remesh/surfaces.h"

namespace voussoir::cli {

namespace {

struct SurfaceArgs {
  std::string name;
  std::filesystem::path out;
  bool list = false;
  /// Parameter name (without "--") -> its value as typed and its option.
  std::map<std::string, std::pair<std::string, CLI::Option*>> values;
};

double parse_value(const std::string& option, const std::string& text) {
  double v = 0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || p != text.data() + text.size() || !std::isfinite(v))
    throw InputError("--" + option, 0, fmt::format("'{}' is not a number", text));
  if (std::fabs(v) > kMaxCoordinate)
    throw InputError("--" + option, 0,
                     fmt::format("{} is too large: coordinates must be at most {:g} in "
                                 "magnitude (the readers refuse larger ones); give a smaller one",
                                 text, kMaxCoordinate));
  return v;
}

std::string parameter_list(const SurfaceKind& kind) {
  std::string s;
  for (const auto& p : kind.parameters)
    s += fmt::format("{}--{} {}", s.empty() ? "" : " ", p.name, p.default_value);
  return s;
}

}  // namespace

Runner add_surface_command(CLI::App& app) {
  auto args = std::make_shared<SurfaceArgs>();
  std::string help =
      "Write a procedural guiding surface as a triangle mesh OBJ (disk topology, normals up or\n"
      "outward, lengths in model units, angles in degrees), to parameterize and map a tiling on.\n"
      "NAME and its parameters (defaults shown):";
  for (const auto& kind : surface_kinds())
    help +=
        fmt::format("\n  {:<15} {}\n  {:<15} {}", kind.name, kind.help, "", parameter_list(kind));
  CLI::App* cmd = app.add_subcommand("surface", help);
  cmd->add_option("name", args->name, "the surface (see --list)");
  cmd->add_option("-o,--output", args->out, "the OBJ file to write");
  cmd->add_flag("--list", args->list, "print the surfaces and their parameters and exit");
  // One option per parameter name; each says which surfaces take it.
  std::map<std::string, std::string> used_by;
  for (const auto& kind : surface_kinds())
    for (const auto& p : kind.parameters)
      used_by[p.name] += (used_by[p.name].empty() ? "" : ", ") + kind.name;
  for (const auto& [name, kinds] : used_by) {
    auto& slot = args->values[name];
    slot.second =
        cmd->add_option("--" + name, slot.first, "parameter of: " + kinds)->option_text("VALUE");
  }
  return [args]() -> int {
    if (args->list) {
      for (const auto& kind : surface_kinds()) {
        fmt::print("{:<15} {}\n", kind.name, kind.help);
        for (const auto& p : kind.parameters)
          fmt::print("  --{:<12} {:<6} {}\n", p.name, p.default_value, p.help);
      }
      return kOk;
    }
    if (args->name.empty())
      throw InputError("surface", 0, "missing NAME (see 'voussoir surface --list')");
    const auto& kinds = surface_kinds();
    const auto kind = std::find_if(kinds.begin(), kinds.end(),
                                   [&](const SurfaceKind& k) { return k.name == args->name; });
    if (kind == kinds.end()) {
      std::string known;
      for (const auto& k : kinds) known += (known.empty() ? "" : ", ") + k.name;
      throw InputError("surface", 0,
                       fmt::format("unknown surface '{}' (known: {})", args->name, known));
    }
    SurfaceParameters parameters;
    for (const auto& [name, slot] : args->values) {
      if (slot.second->count() == 0) continue;
      if (std::none_of(kind->parameters.begin(), kind->parameters.end(),
                       [&](const SurfaceParameter& p) { return p.name == name; })) {
        std::string own;
        for (const auto& p : kind->parameters) own += (own.empty() ? "--" : ", --") + p.name;
        throw InputError("--" + name, 0,
                         fmt::format("surface '{}' has no such parameter (its parameters: {})",
                                     kind->name, own));
      }
      parameters[name] = parse_value(name, slot.first);
    }
    if (args->out.empty())
      throw InputError("--output", 0, "missing: give the OBJ file to write with -o");
    check_output_file(args->out, "--output");
    PolyMesh mesh;
    try {
      mesh = make_surface(kind->name, parameters);
    } catch (const std::invalid_argument& e) {
      throw InputError("surface", 0, e.what());
    }
    std::string command = "voussoir surface " + kind->name;
    for (const auto& p : kind->parameters) {
      const auto it = parameters.find(p.name);
      command +=
          fmt::format(" --{} {}", p.name, it == parameters.end() ? p.default_value : it->second);
    }
    ObjWriteOptions options;
    options.comments = {command, fmt::format("{}: {}", kind->name, kind->help)};
    write_obj(args->out, mesh, options);
    double area = 0;
    for (const auto& f : mesh.faces) {
      const Vec3 a = mesh.vertices[f[0]];
      area += 0.5 * norm(cross(mesh.vertices[f[1]] - a, mesh.vertices[f[2]] - a));
    }
    Vec3 lo = mesh.vertices.front(), hi = lo;
    for (const Vec3& p : mesh.vertices) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    fmt::print(
        "{}: {} vertices, {} triangles, area {:.6g}, bounding box [{:.4g}, {:.4g}] x [{:.4g}, "
        "{:.4g}] x "
        "[{:.4g}, {:.4g}]; wrote {}\n",
        kind->name, mesh.vertices.size(), mesh.faces.size(), area, lo.x, hi.x, lo.y, hi.y, lo.z,
        hi.z, args->out.string());
    return kOk;
  };
}

}  // namespace voussoir::cli
