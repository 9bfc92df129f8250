#include "studio/studio_server.h"

#include <fmt/format.h>
#include <httplib.h>
#include <zip.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "studio/studio_page.h"
#include "voussoir/analysis/requirement.h"
#include "voussoir/export/detail/web_sources.h"
#include "voussoir/export/fabrication.h"
#include "voussoir/export/report.h"
#include "voussoir/export/shell_files.h"
#include "voussoir/io/atomic_file.h"
#include "voussoir/io/base_mesh_file.h"
#include "voussoir/io/blocks.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/pipeline/outputs.h"
#include "voussoir/pipeline/run.h"
#include "voussoir/progress.h"
#include "voussoir/remesh/parameterize.h"
#include "voussoir/remesh/remesh.h"
#include "voussoir/remesh/surfaces.h"
#include "voussoir/remesh/tilings.h"

namespace voussoir::studio {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// A request the studio refuses: its HTTP status and a message for the page.
struct RequestError : std::runtime_error {
  int status;
  RequestError(int s, const std::string& message) : std::runtime_error(message), status(s) {}
};

/// Thrown from a cancelled job's progress reports, to end its pipeline.
struct Cancelled : std::exception {};

void send_json(httplib::Response& res, const json& j, int status = 200) {
  res.status = status;
  res.set_content(j.dump(), "application/json");
}

json body_json(const httplib::Request& req) {
  try {
    return json::parse(req.body);
  } catch (const json::exception& e) {
    throw RequestError(400, fmt::format("the request body is not JSON: {}", e.what()));
  }
}

/// A name made of letters, digits, '-', '_' and one '.' extension at most: what the studio
/// accepts of a request as a file name (so no path reaches the file system unchecked).
bool safe_name(const std::string& name) {
  static const std::regex ok("[A-Za-z0-9_-]{1,64}(\\.[A-Za-z0-9]{1,8})?");
  return std::regex_match(name, ok);
}

double number(const json& j, const char* key, double fallback) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number() || !std::isfinite(j[key].get<double>()))
    throw RequestError(400, fmt::format("\"{}\" must be a number", key));
  return j[key].get<double>();
}

/// The whole number j[key] (at least `least`), or `fallback` when absent.
int whole_number(const json& j, const char* key, int fallback, int least) {
  const double x = number(j, key, fallback);
  if (x != std::floor(x) || x < least || x > 1e9)
    throw RequestError(400, fmt::format("\"{}\" must be a whole number >= {}", key, least));
  return static_cast<int>(x);
}

/// The boolean j[key], or `fallback` when absent.
bool flag(const json& j, const char* key, bool fallback) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_boolean())
    throw RequestError(400, fmt::format("\"{}\" must be true or false", key));
  return j[key].get<bool>();
}

/// Flat arrays of a mesh for the page: vertices [x, y, z, ...], faces [[i, j, k, ...], ...].
json mesh_json(const PolyMesh& m) {
  std::vector<double> v;
  v.reserve(3 * m.vertices.size());
  for (const Vec3& p : m.vertices) v.insert(v.end(), {p.x, p.y, p.z});
  return {{"vertices", v}, {"faces", m.faces}};
}

/// The studio's files: uploads/ and runs/ under the workdir.
class Workdir {
 public:
  explicit Workdir(fs::path root) : root_(fs::absolute(std::move(root))) {
    std::error_code ec;
    fs::create_directories(root_ / "uploads", ec);
    fs::create_directories(root_ / "runs", ec);
    if (ec || !fs::is_directory(root_ / "runs"))
      throw InputError(root_.string(), 0,
                       "cannot make the studio's working directory here (give --workdir a new "
                       "or existing directory it may write into)");
  }
  fs::path upload(const std::string& name) const {
    if (!safe_name(name)) throw RequestError(400, fmt::format("bad upload name '{}'", name));
    return root_ / "uploads" / name;
  }
  fs::path runs() const { return root_ / "runs"; }
  fs::path run(int id) const { return runs() / fmt::format("run-{:04d}", id); }
  /// A file of run `id` named by a request: at most three checked path parts, inside the run.
  fs::path run_file(int id, const std::string& rel) const {
    fs::path out = run(id);
    int parts = 0;
    for (const auto& part : fs::path(rel)) {
      if (!safe_name(part.string()) || ++parts > 3)
        throw RequestError(404, fmt::format("no such file '{}'", rel));
      out /= part;
    }
    return out;
  }

 private:
  fs::path root_;
};

/// A surface file (OBJ, OFF, PLY or STL by its extension), polygons triangulated.
PolyMesh read_surface(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".obj") return triangulated(read_obj(path).mesh);
  if (ext == ".off" || ext == ".ply" || ext == ".stl") return triangulated(read_blocks(path).mesh);
  throw RequestError(400, "a surface is an .obj, .off, .ply or .stl file");
}

/// The base mesh a request names ({"base_mesh": NAME}), or none.
std::optional<PolyMesh> base_mesh_of(const json& surface, const Workdir& dir) {
  if (!surface.is_object() || !surface.contains("base_mesh")) return std::nullopt;
  return read_base_mesh(dir.upload(surface.value("base_mesh", ""))).mesh;
}

/// The surface a request names: {"kind": "dome", "parameters": {...}} or {"upload": NAME}.
PolyMesh surface_of(const json& j, const Workdir& dir) {
  if (!j.is_object()) throw RequestError(400, "\"surface\" must be an object");
  try {
    if (j.contains("upload")) return read_surface(dir.upload(j.value("upload", "")));
    SurfaceParameters parameters;
    const json given = j.value("parameters", json::object());  // kept alive for the loop
    if (!given.is_object()) throw RequestError(400, "\"parameters\" must be an object");
    for (const auto& [k, v] : given.items()) {
      if (!v.is_number())
        throw RequestError(400, fmt::format("parameter '{}' must be a number", k));
      parameters[k] = v.get<double>();
    }
    return make_surface(j.value("kind", "dome"), parameters);
  } catch (const std::invalid_argument& e) {  // InputError too
    throw RequestError(400, e.what());
  }
}

/// The tiling a request names: {"name": "4^4"} or {"upload": NAME, "repeat": bool}.
TilingSource tiling_of(const json& j, const Workdir& dir) {
  if (!j.is_object()) throw RequestError(400, "\"tiling\" must be an object");
  try {
    if (j.contains("upload")) {
      PolyMesh t = read_tiling(dir.upload(j.value("upload", "")));
      if (j.value("repeat", false)) return RepeatedCell{std::move(t), std::nullopt};
      return GivenTiling{std::move(t)};
    }
    const std::string name = j.value("name", "4^4");
    find_archimedean_tiling(name);
    return NamedTiling{name};
  } catch (const std::invalid_argument& e) {
    throw RequestError(400, e.what());
  }
}

TilingPlacement placement_of(const json& j) {
  TilingPlacement p;
  p.scale = number(j, "scale", 1);
  p.rotation_deg = number(j, "rotation", 0);
  if (j.contains("offset")) {
    if (!j["offset"].is_array() || j["offset"].size() != 2 || !j["offset"][0].is_number() ||
        !j["offset"][1].is_number())
      throw RequestError(400, "\"offset\" must be [x, y]");
    p.offset = {j["offset"][0].get<double>(), j["offset"][1].get<double>()};
  }
  if (!(p.scale > 0)) throw RequestError(400, "the scale must be a positive number");
  return p;
}

/// Prepared surfaces by request, the last few kept: a placement change re-maps the tiling on
/// the parameterization it already has.
class SurfaceCache {
 public:
  std::shared_ptr<const PreparedSurface> get(const json& surface, const Workdir& dir) {
    const std::string key = surface.dump();
    {
      std::lock_guard lock(mutex_);
      for (const auto& [k, s] : entries_)
        if (k == key) return s;
    }
    auto prepared = std::make_shared<const PreparedSurface>(prepare(surface, dir));
    std::lock_guard lock(mutex_);
    entries_.emplace_front(key, prepared);
    if (entries_.size() > 4) entries_.pop_back();
    return prepared;
  }

 private:
  static PreparedSurface prepare(const json& surface, const Workdir& dir) {
    try {
      return prepare_surface(surface_of(surface, dir));
    } catch (const std::invalid_argument& e) {
      throw RequestError(400, e.what());
    }
  }
  std::mutex mutex_;
  std::deque<std::pair<std::string, std::shared_ptr<const PreparedSurface>>> entries_;
};

/// The tiles map_tiling() dropped, by reason.
json dropped_json(const MappedBaseMesh& m) {
  return {{"outside", m.dropped_outside},
          {"holes", m.dropped_holes},
          {"disconnected", m.dropped_disconnected},
          {"pinched", m.dropped_nonmanifold}};
}

/// The preview of a placement: the mapped base mesh, the placed tiling and its fate in uv, the
/// surface's uv triangles, coverage, dropped polygons and the ARAP distortion.
json preview(const json& request, SurfaceCache& cache, const Workdir& dir) {
  if (const auto base = base_mesh_of(request.value("surface", json::object()), dir))
    return {{"base_mesh", mesh_json(*base)},
            {"kept", base->faces.size()},
            {"dropped", dropped_json(MappedBaseMesh{})},
            {"uncovered_fraction", 0},
            {"given_base_mesh", true}};
  const auto surface = cache.get(request.value("surface", json::object()), dir);
  PlacedTiling placed;
  try {
    placed = place_tiling(*surface, tiling_of(request.value("tiling", json::object()), dir),
                          placement_of(request));
  } catch (const std::invalid_argument& e) {
    throw RequestError(400, e.what());
  }
  const MappedBaseMesh& m = placed.mapped;
  std::vector<double> uv;
  for (const Uv& q : surface->parameterization.uv) uv.insert(uv.end(), {q[0], q[1]});
  const auto& d = surface->parameterization.distortion;
  return {{"base_mesh", mesh_json(m.mesh)},
          {"tiling_uv", mesh_json(placed.tiling_placed)},
          {"tiling_fate", m.tiling_fate},
          {"surface_uv", {{"uv", uv}, {"faces", surface->filled.mesh.faces}}},
          {"kept", m.kept},
          {"dropped", dropped_json(m)},
          {"uncovered_fraction", m.uncovered_fraction},
          {"distortion",
           {{"sigma_min", d.sigma_min},
            {"sigma_max", d.sigma_max},
            {"flipped", surface->parameterization.flipped_triangles.size()}}}};
}

/// A run of the pipeline: its request, state and progress events.
struct Job {
  int id = 0;
  json request;
  std::string status = "queued";  ///< queued, running, done, failed, cancelled
  std::string summary, error;
  std::vector<std::string> events;  ///< JSON text of each progress event
  std::atomic<bool> cancel{false};
};

/// Forwards a job's progress to its event list; throws Cancelled once the job is cancelled.
class JobProgress : public Progress {
 public:
  JobProgress(Job& job, std::mutex& mutex, std::condition_variable& changed)
      : job_(job), mutex_(mutex), changed_(changed) {}
  void report(const ProgressEvent& e, bool final) override {
    if (job_.cancel) throw Cancelled();
    {
      std::lock_guard lock(mutex_);
      job_.events.push_back(json{
          {"stage", e.stage},
          {"step", e.step},
          {"total", e.total},
          {"message", e.message},
          {"final", final}}.dump());
    }
    changed_.notify_all();
  }

 private:
  Job& job_;
  std::mutex& mutex_;
  std::condition_variable& changed_;
};

/// The merge options a request gives, as `voussoir run`'s merge flags set them:
/// modify_candidates (m) and target_candidates (n), 0 = all; target_templates (K, 0 = off);
/// fixed_boundary, merge_polygons, join_shapes.
MergeOptions merge_options_of(const json& r) {
  MergeOptions m;
  m.modify_candidates = whole_number(r, "modify_candidates", m.modify_candidates, 0);
  m.target_candidates = whole_number(r, "target_candidates", m.target_candidates, 0);
  m.target_templates = whole_number(r, "target_templates", 0, 0);
  m.change_boundary_sides = !flag(r, "fixed_boundary", false);
  m.merge_polygon_clusters = flag(r, "merge_polygons", false);
  m.join_by_shape = flag(r, "join_shapes", true);
  return m;
}

/// Runs the options a request gives, as `voussoir run` would with them.
RunOptions run_options(const json& r, const Workdir& dir) {
  RunOptions o;
  if (auto base = base_mesh_of(r.value("surface", json::object()), dir)) {
    o.base_mesh = std::move(base);  // remeshing skipped; the base mesh is its own surface
  } else {
    o.surface = surface_of(r.value("surface", json::object()), dir);
    o.tiling = tiling_of(r.value("tiling", json::object()), dir);
    o.placement = placement_of(r);
  }
  o.thickness = number(r, "thickness", 0);
  if (!(o.thickness > 0)) throw RequestError(400, "give the thickness (model units)");
  o.edge_clusters = static_cast<int>(number(r, "ke", 0));
  o.dihedral_clusters = static_cast<int>(number(r, "kd", 0));
  if ((o.edge_clusters > 0) != (o.dihedral_clusters > 0) || o.edge_clusters < 0 ||
      o.dihedral_clusters < 0)
    throw RequestError(400, "give both K_E and K_D (at least 1), or neither (the outer loop)");
  o.merge_clusters = flag(r, "merge", true);
  o.merge = merge_options_of(r);
  o.max_attempts = whole_number(r, "max_attempts", o.max_attempts, 1);
  if (flag(r, "require_stand", false)) o.require_stand = StandRequirement{};
  return o;
}

/// A finished run's Table 1-shaped row with its fidelity, and its equilibrium verdict, as its
/// run.json has them (null when it cannot be read).
json row_of(const fs::path& run) {
  std::ifstream in(run / "run.json");
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("result")) return nullptr;
  return {{"result", j["result"]}, {"equilibrium", j.value("equilibrium", json())}};
}

/// The queue of jobs and the workers that run them, `jobs` at a time.
class Jobs {
 public:
  Jobs(const Workdir& dir, int workers) : dir_(dir) {
    // The runs of earlier sessions in this workdir: listed, and never written over.
    std::vector<int> earlier;
    for (const auto& entry : fs::directory_iterator(dir_.runs())) {
      static const std::regex name("run-(\\d{4,9})");
      std::smatch m;
      const std::string file = entry.path().filename().string();
      if (std::regex_match(file, m, name)) earlier.push_back(std::stoi(m[1].str()));
    }
    std::sort(earlier.begin(), earlier.end());
    for (int id : earlier) {
      auto job = std::make_shared<Job>();
      job->id = id;
      const bool done = fs::exists(dir_.run(id) / "run.json");
      job->status = done ? "done" : "stopped";
      job->summary = done ? "(an earlier session's run)" : "(did not finish in an earlier session)";
      all_.push_back(job);
    }
    for (int k = 0; k < std::max(1, workers); ++k) workers_.emplace_back([this] { work(); });
  }
  ~Jobs() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
      for (auto& j : all_) j->cancel = true;
    }
    changed_.notify_all();
    for (auto& w : workers_) w.join();
  }

  /// Queues a run; throws RequestError for options it refuses before anything runs.
  int submit(const json& request) {
    run_options(request, dir_);  // checked now, so that a bad request is a 400, not a failed job
    std::lock_guard lock(mutex_);
    auto job = std::make_shared<Job>();
    job->id = all_.empty() ? 1 : all_.back()->id + 1;
    job->request = request;
    // The run's directory is made now, holding its request: its number is taken for good.
    write_file_atomically(dir_.run(job->id) / "request.json", request.dump(2) + "\n");
    all_.push_back(job);
    queue_.push_back(job);
    changed_.notify_all();
    return job->id;
  }

  std::shared_ptr<Job> find(int id) {
    std::lock_guard lock(mutex_);
    for (const auto& j : all_)
      if (j->id == id) return j;
    throw RequestError(404, fmt::format("no run {}", id));
  }

  json list() {
    std::lock_guard lock(mutex_);
    json out = json::array();
    for (const auto& j : all_)
      out.push_back({{"id", j->id},
                     {"status", j->status},
                     {"summary", j->summary},
                     {"error", j->error},
                     {"events", j->events.size()},
                     {"request", j->request},
                     {"row", j->status == "done" ? row_of(dir_.run(j->id)) : json()}});
    return out;
  }

  bool cancel(int id) {
    auto job = find(id);
    std::lock_guard lock(mutex_);
    if (job->status != "queued" && job->status != "running") return false;
    job->cancel = true;
    if (job->status == "queued") job->status = "cancelled";
    changed_.notify_all();
    return true;
  }

  /// Calls `send` with every event of the job from `next` on, waiting up to a second for
  /// more; returns whether the job has ended (and every event was sent).
  bool stream(Job& job, std::size_t& next, const std::function<void(const std::string&)>& send) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::seconds(1),
                      [&] { return next < job.events.size() || ended(job) || stopping_; });
    std::vector<std::string> fresh(job.events.begin() + static_cast<long>(next), job.events.end());
    next = job.events.size();
    const bool done = ended(job) || stopping_;
    lock.unlock();
    for (const auto& e : fresh) send(e);
    return done;
  }

  json state(const Job& job) {
    std::lock_guard lock(mutex_);
    return {{"id", job.id}, {"status", job.status}, {"summary", job.summary}, {"error", job.error}};
  }

 private:
  static bool ended(const Job& j) { return j.status != "queued" && j.status != "running"; }

  void work() {
    while (true) {
      std::shared_ptr<Job> job;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        if (stopping_) return;
        job = queue_.front();
        queue_.pop_front();
        if (job->status != "queued") continue;  // cancelled while queued
        job->status = "running";
      }
      changed_.notify_all();
      run(*job);
      changed_.notify_all();
    }
  }

  void run(Job& job) {
    std::string status = "done", summary, error;
    try {
      const RunOptions o = run_options(job.request, dir_);
      JobProgress progress(job, mutex_, changed_);
      const RunResult r = run_pipeline(o, &progress);
      const fs::path out = dir_.run(job.id);
      write_run_directory(o, r, out, {out / "shell.glb", true});
      write_fabrication(read_shell_files(out), out / "fabrication", FabricationUnits{});
      summary = run_summary_line(r);
    } catch (const Cancelled&) {
      status = "cancelled";
    } catch (const std::exception& e) {
      status = "failed", error = e.what();
    }
    std::lock_guard lock(mutex_);
    job.status = status, job.summary = summary, job.error = error;
  }

  const Workdir& dir_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::shared_ptr<Job>> all_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::vector<std::thread> workers_;
  bool stopping_ = false;
};

/// The bytes of a file.
std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The run's directory as a zip archive (libzip), written to `scratch`, read and removed.
std::string zipped(const fs::path& run, const fs::path& scratch) {
  int error = 0;
  zip_t* z = zip_open(scratch.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  if (!z) throw std::runtime_error("cannot make the zip archive");
  for (const auto& entry : fs::recursive_directory_iterator(run)) {
    if (!entry.is_regular_file()) continue;
    const std::string name =
        (run.filename() / entry.path().lexically_relative(run)).generic_string();
    zip_source_t* source = zip_source_file(z, entry.path().c_str(), 0, -1);
    if (!source || zip_file_add(z, name.c_str(), source, ZIP_FL_ENC_UTF_8) < 0) {
      if (source) zip_source_free(source);
      zip_discard(z);
      throw std::runtime_error(fmt::format("cannot add {} to the zip archive", name));
    }
  }
  if (zip_close(z) != 0) {
    zip_discard(z);
    throw std::runtime_error("cannot write the zip archive");
  }
  std::string data = file_bytes(scratch);
  std::error_code ec;
  fs::remove(scratch, ec);
  return data;
}

int run_id(const httplib::Request& req) {
  try {
    return std::stoi(req.matches[1].str());
  } catch (const std::exception&) {
    throw RequestError(404, "no such run");
  }
}

const char* content_type(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".glb") return "model/gltf-binary";
  if (ext == ".csv" || ext == ".obj" || ext == ".txt" || ext == ".md") return "text/plain";
  return "application/octet-stream";
}

/// Wraps a handler: a RequestError or any exception becomes a JSON error, never a crash.
httplib::Server::Handler guarded(
    std::function<void(const httplib::Request&, httplib::Response&)> f) {
  return [f = std::move(f)](const httplib::Request& req, httplib::Response& res) {
    try {
      f(req, res);
    } catch (const RequestError& e) {
      send_json(res, {{"error", e.what()}}, e.status);
    } catch (const InputError& e) {  // a file or value the request named
      send_json(res, {{"error", e.what()}}, 400);
    } catch (const std::invalid_argument& e) {
      send_json(res, {{"error", e.what()}}, 400);
    } catch (const std::exception& e) {
      send_json(res, {{"error", e.what()}}, 500);
    }
  };
}

std::atomic<httplib::Server*> g_server{nullptr};

void stop_on_signal(int) {
  if (httplib::Server* s = g_server.load()) s->stop();
}

void add_page_routes(httplib::Server& svr) {
  const auto serve = [&svr](const char* path, std::string (*text)(), const char* type) {
    svr.Get(path, [text, type](const httplib::Request&, httplib::Response& res) {
      res.set_content(text(), type);
    });
  };
  serve("/", &studio_html, "text/html; charset=utf-8");
  // The reports the studio serves ask for one (the page itself has none).
  svr.Get("/favicon.ico",
          [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
  serve("/studio.js", &studio_js, "text/javascript");
  serve("/three.module.js", &detail::three_module_source, "text/javascript");
  serve("/OrbitControls.js", &detail::three_orbit_controls_source, "text/javascript");
}

void add_api_routes(httplib::Server& svr, const Workdir& dir, SurfaceCache& cache, Jobs& jobs) {
  svr.Get("/api/options", guarded([](const httplib::Request&, httplib::Response& res) {
            json surfaces = json::array();
            for (const SurfaceKind& k : surface_kinds()) {
              json params = json::object();
              for (const auto& p : k.parameters) params[p.name] = p.default_value;
              surfaces.push_back({{"name", k.name}, {"help", k.help}, {"parameters", params}});
            }
            send_json(res, {{"surfaces", surfaces}, {"tilings", archimedean_tiling_names()}});
          }));
  svr.Post("/api/upload", guarded([&dir](const httplib::Request& req, httplib::Response& res) {
             const std::string name = req.get_param_value("name");
             const std::string kind = req.get_param_value("kind");
             const fs::path path = dir.upload(name);
             // Read as the studio will read it, from a scratch copy; kept only when it reads.
             const fs::path scratch = dir.upload("scratch-" + name);
             write_file_atomically(scratch, req.body);
             PolyMesh mesh;
             try {
               mesh = kind == "tiling"      ? read_tiling(scratch)
                      : kind == "base-mesh" ? read_base_mesh(scratch).mesh
                                            : read_surface(scratch);
             } catch (...) {
               std::error_code ec;
               fs::remove(scratch, ec);
               throw;
             }
             fs::rename(scratch, path);
             send_json(res, {{"upload", name},
                             {"vertices", mesh.vertices.size()},
                             {"faces", mesh.faces.size()}});
           }));
  svr.Post(
      "/api/preview", guarded([&](const httplib::Request& req, httplib::Response& res) {
        const auto start = Clock::now();
        send_json(res, preview(body_json(req), cache, dir));
        // The time apart from the result, in a header.
        res.set_header(
            "X-Voussoir-Seconds",
            fmt::format("{:.4f}", std::chrono::duration<double>(Clock::now() - start).count()));
      }));
  svr.Post("/api/runs", guarded([&jobs](const httplib::Request& req, httplib::Response& res) {
             send_json(res, {{"id", jobs.submit(body_json(req))}}, 201);
           }));
  svr.Get("/api/runs", guarded([&jobs](const httplib::Request&, httplib::Response& res) {
            send_json(res, jobs.list());
          }));
  svr.Get(R"(/api/runs/(\d+))",
          guarded([&jobs](const httplib::Request& req, httplib::Response& res) {
            send_json(res, jobs.state(*jobs.find(run_id(req))));
          }));
  svr.Post(R"(/api/runs/(\d+)/cancel)",
           guarded([&jobs](const httplib::Request& req, httplib::Response& res) {
             send_json(res, {{"cancelled", jobs.cancel(run_id(req))}});
           }));
  svr.Get(R"(/api/runs/(\d+)/events)",
          guarded([&jobs](const httplib::Request& req, httplib::Response& res) {
            auto job = jobs.find(run_id(req));
            auto next = std::make_shared<std::size_t>(0);
            res.set_chunked_content_provider(
                "text/event-stream", [&jobs, job, next](std::size_t, httplib::DataSink& sink) {
                  const auto send = [&sink](const std::string& data) {
                    const std::string line = "data: " + data + "\n\n";
                    sink.write(line.data(), line.size());
                  };
                  if (!jobs.stream(*job, *next, send)) {
                    sink.write(":\n\n", 3);  // keeps the connection alive
                    return true;
                  }
                  const std::string end = "event: end\ndata: " + jobs.state(*job).dump() + "\n\n";
                  sink.write(end.data(), end.size());
                  sink.done();
                  return true;
                });
          }));
  // The directory of a run that has results (a 404 for one that is not done).
  const auto finished = [&dir, &jobs](const httplib::Request& req) {
    const int id = run_id(req);
    if (jobs.state(*jobs.find(id))["status"] != "done")
      throw RequestError(404, fmt::format("run {} has no results", id));
    return dir.run(id);
  };
  svr.Get(R"(/api/runs/(\d+)/view)",
          guarded([finished](const httplib::Request& req, httplib::Response& res) {
            res.set_content(report_view_json(read_shell_files(finished(req))), "application/json");
          }));
  svr.Get(R"(/api/runs/(\d+)/zip)",
          guarded([&dir, finished](const httplib::Request& req, httplib::Response& res) {
            const fs::path run = finished(req);
            const int id = run_id(req);
            res.set_content(zipped(run, dir.runs() / fmt::format(".run-{:04d}.zip", id)),
                            "application/zip");
            res.set_header("Content-Disposition",
                           fmt::format("attachment; filename=\"{}.zip\"", run.filename().string()));
          }));
  svr.Get(R"(/runs/(\d+)/(.+))",
          guarded([&dir](const httplib::Request& req, httplib::Response& res) {
            const fs::path file = dir.run_file(run_id(req), req.matches[2].str());
            std::error_code ec;
            if (!fs::is_regular_file(file, ec))
              throw RequestError(404, fmt::format("no such file '{}'", req.matches[2].str()));
            res.set_content(file_bytes(file), content_type(file));
          }));
}

}  // namespace

int serve_studio(const StudioOptions& options) {
  const Workdir dir(options.workdir);
  SurfaceCache cache;
  Jobs jobs(dir, options.jobs);
  httplib::Server svr;
  svr.set_payload_max_length(options.max_upload_bytes);
  svr.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        send_json(res, {{"error", "internal error"}}, 500);
      });
  svr.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty())
      send_json(res,
                {{"error", res.status == 413 ? "the request body is too large"
                                             : fmt::format("HTTP {}", res.status)}},
                res.status);
  });
  add_page_routes(svr);
  add_api_routes(svr, dir, cache, jobs);
  const int port = options.port == 0
                       ? svr.bind_to_any_port(options.host)
                       : (svr.bind_to_port(options.host, options.port) ? options.port : -1);
  if (port < 0)
    throw InputError(
        "--port", 0,
        fmt::format("cannot listen on {}:{} (in use, or not an address of this machine)",
                    options.host, options.port));
  if (options.host != "127.0.0.1" && options.host != "localhost" && options.host != "::1")
    fmt::print(stderr,
               "voussoir: warning: the studio listens on {}: anyone who can reach this address "
               "can run jobs and read the workdir\n",
               options.host);
  fmt::print("voussoir studio: http://{}:{}/ (workdir {}); Ctrl-C stops it\n", options.host, port,
             fs::absolute(options.workdir).string());
  std::fflush(stdout);
  g_server = &svr;
  std::signal(SIGINT, stop_on_signal);
  std::signal(SIGTERM, stop_on_signal);
  svr.listen_after_bind();
  g_server = nullptr;
  return 0;
}

}  // namespace voussoir::studio
