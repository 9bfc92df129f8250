// `voussoir tiling`: write one of the 11 Archimedean tilings as an OBJ file.
#include <fmt/format.h>

#include <charconv>
#include <map>
#include <memory>

#include "commands.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/remesh/tilings.h"

namespace voussoir::cli {

namespace {

struct TilingArgs {
  std::string name, size;
  std::filesystem::path out;
  bool list = false;
};

/// "W,H" → (W, H), both positive and finite.
std::pair<double, double> parse_size(const std::string& text) {
  const auto comma = text.find(',');
  auto number = [&](std::string_view s) {
    double v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v) || v <= 0)
      throw InputError("--size", 0,
                       fmt::format("expected W,H (two positive numbers), got '{}'", text));
    return v;
  };
  if (comma == std::string::npos)
    throw InputError("--size", 0,
                     fmt::format("expected W,H (two positive numbers), got '{}'", text));
  const std::string_view all(text);
  return {number(all.substr(0, comma)), number(all.substr(comma + 1))};
}

std::string polygon_word(int n, int count) {
  static const std::map<int, std::string> names = {
      {3, "triangle"}, {4, "square"}, {6, "hexagon"}, {8, "octagon"}, {12, "dodecagon"}};
  const auto it = names.find(n);
  const std::string word = it != names.end() ? it->second : fmt::format("{}-gon", n);
  return fmt::format("{} {}{}", count, word, count == 1 ? "" : "s");
}

}  // namespace

Runner add_tiling_command(CLI::App& app) {
  auto args = std::make_shared<TilingArgs>();
  CLI::App* cmd = app.add_subcommand(
      "tiling",
      "Write an Archimedean tiling (regular polygons, unit edge length, counter-clockwise in the\n"
      "xy plane) that covers the rectangle [0,W]x[0,H]: every tile that overlaps it, plus the few\n"
      "needed to make the mesh a disk. NAME is a vertex configuration such as 4.8^2, 3^2-4-3-4 or\n"
      "3.3.3.3.6, or a common name such as snub-square; --list prints them.");
  cmd->add_option("NAME", args->name, "the tiling (see --list)");
  cmd->add_option("--size", args->size, "W,H: the rectangle [0,W]x[0,H] to cover, in edge lengths");
  cmd->add_option("-o,--output", args->out, "the OBJ file to write");
  cmd->add_flag("--list", args->list, "print the supported tilings and exit");
  return [args]() -> int {
    if (args->list) {
      for (const ArchimedeanTiling& t : archimedean_tilings())
        fmt::print("{:<10} {}\n", t.name, t.common_name);
      return kOk;
    }
    if (args->name.empty())
      throw InputError("tiling", 0, "missing NAME (see 'voussoir tiling --list')");
    if (args->size.empty())
      throw InputError("--size", 0, "missing: give the rectangle to cover as W,H");
    if (args->out.empty())
      throw InputError("--output", 0, "missing: give the OBJ file to write with -o");
    check_output_file(args->out, "--output");
    ArchimedeanTiling tiling;
    try {
      tiling = find_archimedean_tiling(args->name);
    } catch (const std::invalid_argument& e) {
      throw InputError("tiling", 0, e.what());
    }
    const auto [w, h] = parse_size(args->size);
    PolyMesh mesh;
    try {
      mesh = archimedean_tiling(tiling.name, w, h);
    } catch (const std::invalid_argument& e) {
      throw InputError("--size", 0, e.what());
    }
    ObjWriteOptions options;
    options.comments = {
        fmt::format("voussoir tiling {} ({}), unit edge length, covering [0,{}]x[0,{}]",
                    tiling.name, tiling.common_name, w, h)};
    write_obj(args->out, mesh, options);
    std::map<int, int> sizes;
    for (const auto& f : mesh.faces) ++sizes[static_cast<int>(f.size())];
    std::string by_size;
    for (const auto& [n, count] : sizes)
      by_size += (by_size.empty() ? "" : ", ") + polygon_word(n, count);
    fmt::print("{} ({}): {} tiles ({}), {} vertices, covering [0,{}]x[0,{}]; wrote {}\n",
               tiling.name, tiling.common_name, mesh.faces.size(), by_size, mesh.vertices.size(), w,
               h, args->out.string());
    return kOk;
  };
}

}  // namespace voussoir::cli
