#include "voussoir/io/atomic_file.h"

#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE (glibc >= 2.28)
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <functional>
#include <string>
#include <system_error>
#include <thread>

#include "voussoir/io/input_error.h"

namespace voussoir {

namespace {

namespace fs = std::filesystem;

/// The text of an errno value (thread-safe, unlike strerror).
std::string errno_message(int error) {
  return std::error_code(error, std::generic_category()).message();
}

/// Closes a file descriptor on scope exit unless released.
class FdGuard {
 public:
  explicit FdGuard(int fd) : fd_(fd) {}
  FdGuard(const FdGuard&) = delete;
  FdGuard& operator=(const FdGuard&) = delete;
  ~FdGuard() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  /// Closes the descriptor now; returns 0 or the errno of a failed close.
  int close() {
    int result = ::close(fd_) == 0 ? 0 : errno;
    fd_ = -1;
    return result;
  }

 private:
  int fd_;
};

/// Removes a file on scope exit unless dismissed.
class RemoveGuard {
 public:
  explicit RemoveGuard(fs::path path) : path_(std::move(path)) {}
  RemoveGuard(const RemoveGuard&) = delete;
  RemoveGuard& operator=(const RemoveGuard&) = delete;
  ~RemoveGuard() {
    if (!path_.empty()) {
      std::error_code ignored;
      fs::remove(path_, ignored);
    }
  }
  void dismiss() { path_.clear(); }

 private:
  fs::path path_;
};

/// Creates a new, empty temporary file beside `path` (exclusive creation, so concurrent
/// writers never share one). Returns its descriptor and sets `temp`; throws on failure.
int create_temp_file(const fs::path& path, fs::path& temp) {
  // The name combines the pid, the thread and the clock; exclusive creation with a retry
  // counter makes it unique even if those collide.
  const auto seed =
      std::hash<std::thread::id>{}(std::this_thread::get_id()) ^
      static_cast<std::size_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  const std::string stem = "." + path.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                           "-" + std::to_string(seed % 1000000007);
  for (int attempt = 0;; ++attempt) {
    temp = path.parent_path() / (stem + "-" + std::to_string(attempt));
    int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST || attempt >= 100)
      throw InputError(path.string(), 0, "cannot write: " + errno_message(errno));
  }
}

}  // namespace

/// Writes `content` to a fresh temporary file in the target's directory, flushes and closes
/// it (checking every step) and renames it over `path`. On any failure the temporary file is
/// removed and InputError(path, 0, "cannot write: <reason>") is thrown.
void write_file_atomically(const fs::path& path, std::string_view content) {
  const std::string name = path.string();
  if (path.filename().empty() || path.filename() == "." || path.filename() == "..")
    throw InputError(name, 0, "cannot write: not a file name");

  if (const fs::path parent = path.parent_path(); !parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec)
      throw InputError(
          name, 0,
          "cannot write: cannot create directory " + parent.string() + ": " + ec.message());
  }

  fs::path temp;
  FdGuard fd(create_temp_file(path, temp));
  RemoveGuard remove_temp(temp);

  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    ssize_t written = ::write(fd.get(), data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      throw InputError(name, 0, "cannot write: " + errno_message(errno));
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  if (int error = fd.close(); error != 0)
    throw InputError(name, 0, "cannot write: " + errno_message(error));

  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) throw InputError(name, 0, "cannot write: " + ec.message());
  remove_temp.dismiss();
}

namespace {

/// The directory as an absolute path without a trailing separator (so that it has a name and
/// a parent).
fs::path normalized_directory(const fs::path& dir) {
  fs::path d = fs::absolute(dir).lexically_normal();
  if (d.filename().empty()) d = d.parent_path();
  return d;
}

/// True if `path` is `dir` or lies inside it (both absolute and normalized).
bool within(const fs::path& path, const fs::path& dir) {
  const fs::path rel = path.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

/// Exchanges two existing paths atomically, or moves `from` to the absent `to`. Returns 0 or
/// the errno of the failure.
int exchange_or_move(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!fs::exists(to, ec)) return ::rename(from.c_str(), to.c_str()) == 0 ? 0 : errno;
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0) return 0;
  if (errno != EINVAL && errno != ENOSYS) return errno;
  // A file system without the exchange: two renames, with a moment between them in which
  // `to` is absent (its old contents then wait at `from`'s name + ".old").
  const fs::path old = from.string() + ".old";
  fs::remove_all(old, ec);
  if (::rename(to.c_str(), old.c_str()) != 0) return errno;
  if (::rename(from.c_str(), to.c_str()) != 0) return errno;
  return ::rename(old.c_str(), from.c_str()) == 0 ? 0 : errno;
}

}  // namespace

void write_directory_atomically(const fs::path& dir,
                                const std::function<void(const fs::path&)>& write) {
  const fs::path target = normalized_directory(dir);
  const fs::path staging = target.parent_path() / ("." + target.filename().string() + ".staging");
  std::error_code ec;
  if (fs::exists(target, ec) && !fs::is_directory(target, ec))
    throw InputError(dir.string(), 0, "cannot write: it exists and is not a directory");
  fs::remove_all(staging, ec);  // left by a killed run: never a complete result
  if (ec)
    throw InputError(staging.string(), 0, "cannot remove the staging directory: " + ec.message());
  fs::create_directories(target.parent_path(), ec);
  fs::create_directory(staging, ec);
  const fs::path cwd = fs::current_path(ec);
  if (ec || within(cwd, target)) {
    // No room beside it (a parent we may not write), or it holds the working directory,
    // which must not move: written in place, file by file.
    fs::remove_all(staging, ec);
    fs::create_directories(target, ec);
    write(target);
    return;
  }
  if (fs::exists(target, ec))
    fs::copy(target, staging,
             fs::copy_options::recursive | fs::copy_options::copy_symlinks |
                 fs::copy_options::overwrite_existing,
             ec);
  if (ec) throw InputError(dir.string(), 0, "cannot prepare its new contents: " + ec.message());
  try {
    write(staging);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  if (int error = exchange_or_move(staging, target); error != 0)
    throw InputError(dir.string(), 0,
                     "cannot replace it with its new contents (left in " + staging.string() +
                         "): " + errno_message(error));
  fs::remove_all(staging, ec);  // now the old contents
}

}  // namespace voussoir
