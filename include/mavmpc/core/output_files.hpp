#pragma once
/// \file Output directories that two processes cannot share, and files that are either complete
/// or absent. Used by the command line (`run`, `compare`, `fly`); setting-up code:
/// it throws ConfigError, never on a real-time path.
///
///   OutputDirectoryLock lock(out_dir, "mavmpc run --seed 2");   // throws if another holds it
///   AtomicFile log(lock.dir() / "log.csv");
///   write_log_csv(log.stream(), run);
///   log.commit();                                               // fsync + rename into place
///   write_file_atomically(lock.dir() / "results.json", json);  // last: marks the run complete

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace mavmpc {

/// An exclusive lock on an output directory: flock(LOCK_EX | LOCK_NB) on `<dir>/.mavmpc.lock`,
/// held until destruction (or process exit: the kernel releases it, so a killed run leaves no
/// stale lock). The lock file holds one line naming the holder (pid, what it is doing, when it
/// started), quoted in the refusal of the next process. Destruction removes the lock file, and
/// the directory too if this lock created it and it is empty: a refused run leaves nothing.
class OutputDirectoryLock {
 public:
  /// Creates dir (and its parents) if missing and takes the lock. Throws ConfigError naming the
  /// directory and the holder if another process (or another lock in this process) holds it,
  /// or naming the directory and the reason if it cannot be created or locked.
  OutputDirectoryLock(const std::filesystem::path& dir, const std::string& holder);
  ~OutputDirectoryLock();
  OutputDirectoryLock(const OutputDirectoryLock&) = delete;
  OutputDirectoryLock& operator=(const OutputDirectoryLock&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  /// Name of the lock file inside the directory.
  static constexpr const char* kLockFileName = ".mavmpc.lock";

 private:
  std::filesystem::path dir_;
  std::filesystem::path lock_path_;
  bool created_dir_ = false;  ///< the directory did not exist before this lock
  int fd_ = -1;
};

/// A file written under a temporary name in its final directory (`.<name>.tmp.<pid>`) and
/// renamed into place by commit() after an fsync, so a reader (or a crash) sees the old file or
/// the whole new one, never a cut one. Destroyed without commit(), it removes the temporary.
class AtomicFile {
 public:
  /// Opens the temporary file. Throws ConfigError naming the path if it cannot.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes, fsyncs, renames the temporary onto the final name and fsyncs the directory.
  /// Throws ConfigError naming the path and the reason if any of it fails (then the final name
  /// is untouched).
  void commit();

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// AtomicFile in one call.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

/// Name of the marker file a command puts in every directory it creates for its outputs
/// (`runs/`, `plots/`): the proof that a later remove_outputs may delete the directory.
inline constexpr const char* kOutputMarkerName = ".mavmpc-output";

/// Creates dir (and its parents) and the marker file kOutputMarkerName in it, whose one line
/// names the writer ("written by mavmpc compare"). Throws ConfigError naming the directory and
/// the reason if it cannot.
void create_output_directory(const std::filesystem::path& dir, const std::string& writer);

/// Removes the named entries under dir if they exist, e.g. a command's own outputs of an earlier
/// run before it writes new ones. A file is removed; a directory only if it is empty or holds
/// the marker of create_output_directory (it is then removed recursively). Throws ConfigError
/// before removing anything if a named directory holds files without the marker ("<dir>: not
/// removed: ... was not written by mavmpc"), or naming the entry and the reason if one cannot be
/// removed.
void remove_outputs(const std::filesystem::path& dir, const std::vector<std::string>& names);

}  // namespace mavmpc
