#include "mavmpc/core/output_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {
namespace {

namespace fs = std::filesystem;

std::string errno_text() { return std::strerror(errno); }

// fsync of a file or directory by path; false with errno set on failure.
bool fsync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return ok;
}

std::string read_holder(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  if (n <= 0) return "an unknown process";
  std::string s(buf, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s.empty() ? "an unknown process" : s;
}

}  // namespace

OutputDirectoryLock::OutputDirectoryLock(const fs::path& dir, const std::string& holder)
    : dir_(dir) {
  std::error_code ec;
  created_dir_ = !fs::exists(fs::symlink_status(dir_, ec));
  fs::create_directories(dir_, ec);
  if (ec) throw ConfigError(dir_.string() + ": cannot create output directory: " + ec.message());
  if (!fs::is_directory(dir_, ec)) {
    throw ConfigError(dir_.string() + ": cannot use as output directory: not a directory");
  }
  // A refusal must leave nothing behind: not the directory this constructor made.
  struct RemoveCreatedDirOnThrow {
    const OutputDirectoryLock& lock;
    bool armed = true;
    ~RemoveCreatedDirOnThrow() {
      std::error_code ignored;
      if (armed && lock.created_dir_) fs::remove(lock.dir_, ignored);  // only if empty
    }
  } cleanup{*this};
  lock_path_ = dir_ / kLockFileName;
  // The holder removes the lock file when it is done, so a lock taken on a file that was removed
  // (or replaced) meanwhile is not the directory's lock: take it again on the file there now.
  for (int attempt = 0;; ++attempt) {
    fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw ConfigError(lock_path_.string() +
                        ": cannot open the output directory's lock file: " + errno_text());
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string who = read_holder(fd_);
      ::close(fd_);
      fd_ = -1;
      if (err == EWOULDBLOCK) {
        throw ConfigError(dir_.string() + ": output directory is in use by " + who +
                          " (lock file " + lock_path_.string() +
                          "); wait for it to finish or choose another --out");
      }
      throw ConfigError(lock_path_.string() +
                        ": cannot lock the output directory: " + std::strerror(err));
    }
    struct stat held {};
    struct stat there {};
    if (::fstat(fd_, &held) == 0 && ::stat(lock_path_.c_str(), &there) == 0 &&
        held.st_dev == there.st_dev && held.st_ino == there.st_ino) {
      break;
    }
    ::close(fd_);
    fd_ = -1;
    if (attempt == 100) {
      throw ConfigError(lock_path_.string() +
                        ": cannot lock the output directory: the lock file keeps being replaced");
    }
  }
  cleanup.armed = false;
  // The holder line: what the next process quotes when it is refused.
  char when[32] = "";
  const std::time_t now = std::time(nullptr);
  std::tm tm_utc{};
  if (gmtime_r(&now, &tm_utc) != nullptr) {
    std::strftime(when, sizeof(when), "%Y-%m-%dT%H:%M:%SZ", &tm_utc);
  }
  const std::string line =
      "pid " + std::to_string(::getpid()) + " (" + holder + ", started " + when + ")\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
    // The lock is held; only the description for others is missing. Not worth failing a run.
  }
  // Temporaries of an AtomicFile whose process was killed: nobody else can be writing now.
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos) {
      std::error_code ignored;
      fs::remove(e.path(), ignored);
    }
  }
}

OutputDirectoryLock::~OutputDirectoryLock() {
  if (fd_ < 0) return;
  // Removed while still held: a process that opened the old file meanwhile finds, once it holds
  // that file's lock, that the name is gone and locks the file then at the name (constructor).
  ::unlink(lock_path_.c_str());
  ::close(fd_);
  // A directory this lock created and nothing was written into (a refused run): not left behind.
  std::error_code ignored;
  if (created_dir_) fs::remove(dir_, ignored);  // fails, and keeps it, unless it is empty
}

AtomicFile::AtomicFile(fs::path path) : path_(std::move(path)) {
  temp_ = path_.parent_path() /
          ("." + path_.filename().string() + ".tmp." + std::to_string(::getpid()));
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    throw ConfigError(path_.string() + ": cannot write file (temporary " + temp_.string() +
                      "): " + errno_text());
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  if (committed_) return;
  out_.flush();
  const bool written = static_cast<bool>(out_);
  out_.close();
  if (!written || out_.fail()) {
    throw ConfigError(path_.string() + ": cannot write file: " + errno_text());
  }
  if (!fsync_path(temp_, O_RDONLY)) {
    throw ConfigError(path_.string() + ": cannot write file (fsync): " + errno_text());
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    throw ConfigError(path_.string() + ": cannot write file (rename from " + temp_.string() +
                      "): " + errno_text());
  }
  committed_ = true;
  const fs::path parent = path_.parent_path().empty() ? fs::path(".") : path_.parent_path();
  if (!fsync_path(parent, O_RDONLY | O_DIRECTORY)) {
    throw ConfigError(parent.string() + ": cannot sync the directory after writing " +
                      path_.filename().string() + ": " + errno_text());
  }
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

void create_output_directory(const fs::path& dir, const std::string& writer) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw ConfigError(dir.string() + ": cannot create output directory: " + ec.message());
  write_file_atomically(dir / kOutputMarkerName, "written by " + writer + "\n");
}

void remove_outputs(const fs::path& dir, const std::vector<std::string>& names) {
  // Every directory is checked before anything is removed: a refusal leaves all as it was.
  for (const std::string& name : names) {
    const fs::path p = dir / name;
    std::error_code ec;
    if (!fs::is_directory(fs::symlink_status(p, ec)) || fs::is_empty(p, ec) ||
        fs::exists(p / kOutputMarkerName, ec)) {
      continue;
    }
    throw ConfigError(p.string() + ": not removed: this folder holds files but no " +
                      kOutputMarkerName +
                      " marker, so it was not written by mavmpc; move it away or choose another "
                      "--out");
  }
  for (const std::string& name : names) {
    const fs::path p = dir / name;
    std::error_code ec;
    fs::remove_all(p, ec);
    if (ec) throw ConfigError(p.string() + ": cannot remove the earlier output: " + ec.message());
  }
}

}  // namespace mavmpc
