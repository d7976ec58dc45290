#pragma once
// smoothsim::atomic_file — crash-safe output files: every writer writes a temporary file in the
// destination directory, and only a complete, fsynced file is renamed onto the final name. A
// crash, an exception or Ctrl-C therefore leaves either the old file or the new one, never a
// half-written HDF5/JSON/PNG/CSV/HTML file.
//
// Where it lives: metrology/io is the first io folder in the module order, but this target
// (smoothsim::atomic_file) depends on nothing but the C++ standard library and POSIX, so
// calibration_io (which must not depend on metrology, DESIGN.md §1) links it PRIVATE without
// pulling metrology in, and experiments/ links it too. It is kept out of smoothsim::metrology_io
// for that reason; the core modules never link it (they write no files, DESIGN.md §2).
//
// Usage:
//   writeAtomically(path, [&](const std::filesystem::path& tmp) { cv::imwrite(tmp.string(), m); });
//   writeStreamAtomically(path, [&](std::ostream& out) { out << json.dump(2) << '\n'; });
// or, for a writer that spans several steps, an AtomicFile object and commit() at the end.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>
#include <utility>

namespace smoothsim::io {

/// The temporary name for `final_path`, in the same directory (so the rename stays on one file
/// system and is atomic): `<dir>/.<stem>.tmp-<pid>-<n><extension>`, e.g. `out/.map.tmp-4711-3.png`.
/// The extension stays last because some writers (cv::imwrite) choose the format from it. `n`
/// counts up within the process, so two writers of the same file never share a temp name.
std::filesystem::path temporaryPathFor(const std::filesystem::path& final_path);

/// One output file being written. The writer writes to path() (the temporary name; the file is
/// not created here — H5Fcreate, cv::imwrite, std::ofstream and fopen create it themselves);
/// commit() fsyncs it, renames it onto final_path() (replacing an existing file atomically; the
/// replaced file's permission bits are kept) and fsyncs the directory. Destroyed without
/// commit() (an exception, an early return), it removes the temporary file and the final file is
/// untouched. While it is alive, the temporary name is registered for removal by the interrupt
/// cleanup (installInterruptCleanup()).
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&&) = delete;
  AtomicFile& operator=(AtomicFile&&) = delete;

  /// The temporary path the writer must write to.
  const std::filesystem::path& path() const { return temp_path_; }
  /// The destination.
  const std::filesystem::path& finalPath() const { return final_path_; }
  /// True after a successful commit().
  bool committed() const { return committed_; }

  /// Makes the written file visible under finalPath(). Close every handle on path() first
  /// (std::ofstream::close, H5Fclose, fclose). Throws std::runtime_error naming the path when the
  /// writer produced no file, or when fsync or rename fails (the temporary is then removed).
  /// Calling it twice is a caller bug (assert).
  void commit();

 private:
  std::filesystem::path final_path_;
  std::filesystem::path temp_path_;
  int slot_ = -1;  // index in the interrupt-cleanup table, -1 when not registered
  bool committed_ = false;
};

/// Runs `write(temp_path)` and commits; if `write` throws, no final file appears (an existing
/// one is untouched), the temporary is removed and the exception propagates.
template <class Writer>
void writeAtomically(const std::filesystem::path& final_path, Writer&& write) {
  AtomicFile file(final_path);
  std::forward<Writer>(write)(file.path());
  file.commit();
}

/// Opens the temporary with std::ofstream (binary when `binary`), runs `write(stream)`, checks
/// the stream (std::runtime_error naming final_path on a write error, e.g. a full disk), closes
/// it and commits.
void writeStreamAtomically(const std::filesystem::path& final_path,
                           const std::function<void(std::ostream&)>& write,
                           bool binary = false);

/// writeStreamAtomically() of a ready text (JSON, CSV, HTML).
void writeTextAtomically(const std::filesystem::path& final_path, std::string_view text);

/// Installs SIGINT/SIGTERM handlers that remove the temporary files of every live AtomicFile and
/// then end the process by the same signal (exit status 128 + signal, as without the handler).
/// Final files are never touched: a file is either complete under its final name or absent.
/// Call once, from main(); without it an interrupt just leaves `.…tmp-…` files behind.
void installInterruptCleanup();

}  // namespace smoothsim::io
