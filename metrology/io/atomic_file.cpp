#include "metrology/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cassert>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace smoothsim::io {
namespace fs = std::filesystem;

namespace {

// The interrupt cleanup needs the live temporary names inside a signal handler, where only
// async-signal-safe calls are allowed (no allocation, no locks): a fixed table of slots, each a
// path buffer guarded by an atomic state. More than kSlots files open at once just go
// unregistered (their temporaries would be left behind by an interrupt; the finals stay safe).
constexpr int kSlots = 64;
constexpr std::size_t kMaxPath = 4096;
enum SlotState : int { kFree = 0, kClaimed = 1, kLive = 2 };
struct Slot {
  std::atomic<int> state{kFree};
  std::array<char, kMaxPath> path{};
};
std::array<Slot, kSlots> g_slots;
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

int registerTemp(const fs::path& temp) {
  const std::string& s = temp.native();
  if (s.size() + 1 > kMaxPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kClaimed)) {
      std::memcpy(g_slots[i].path.data(), s.c_str(), s.size() + 1);
      g_slots[i].state.store(kLive);
      return i;
    }
  }
  return -1;
}

void unregisterTemp(int slot) {
  if (slot >= 0) g_slots[slot].state.store(kFree);
}

extern "C" void removeTempsAndDie(int sig) {
  for (Slot& slot : g_slots) {
    if (slot.state.load() == kLive) ::unlink(slot.path.data());
  }
  // End the way the default action would (status 128 + sig for the shell).
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// fsync of a file or a directory by path. Some file systems refuse fsync on a directory
// (EINVAL); that only weakens durability, never atomicity, so it is not an error.
void fsyncPath(const fs::path& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) {
    if (directory) return;
    throw std::runtime_error("cannot open " + path.string() + " to sync it: " +
                             std::strerror(errno));
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL && !directory) {
    throw std::runtime_error("cannot sync " + path.string() + ": " + std::strerror(err));
  }
}

}  // namespace

fs::path temporaryPathFor(const fs::path& final_path) {
  static std::atomic<unsigned long> counter{0};
  const unsigned long n = counter.fetch_add(1);
  std::string name(".");  // appended piecewise: "." + std::string trips GCC 12's -Wrestrict
  name.append(final_path.stem().string())
      .append(".tmp-")
      .append(std::to_string(::getpid()))
      .append("-")
      .append(std::to_string(n))
      .append(final_path.extension().string());
  return final_path.parent_path() / name;
}

AtomicFile::AtomicFile(fs::path final_path)
    : final_path_(std::move(final_path)), temp_path_(temporaryPathFor(final_path_)) {
  if (final_path_.filename().empty()) {
    throw std::invalid_argument("output path '" + final_path_.string() + "' names no file");
  }
  slot_ = registerTemp(temp_path_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;  // best effort: the writer may never have created it
    fs::remove(temp_path_, ec);
  }
  unregisterTemp(slot_);
}

void AtomicFile::commit() {
  assert(!committed_ && "AtomicFile::commit() called twice");
  std::error_code ec;
  if (!fs::is_regular_file(temp_path_, ec)) {
    throw std::runtime_error("writing " + final_path_.string() + " produced no file");
  }
  // A replaced file keeps its permission bits (a config rewritten by `experiment fit`, a
  // group-writable results file); a new one gets the umask's, as any created file.
  const fs::file_status previous = fs::status(final_path_, ec);
  if (!ec && fs::is_regular_file(previous)) fs::permissions(temp_path_, previous.permissions(), ec);
  fsyncPath(temp_path_, false);
  fs::rename(temp_path_, final_path_, ec);
  if (ec) {
    throw std::runtime_error("cannot rename " + temp_path_.string() + " to " +
                             final_path_.string() + ": " + ec.message());
  }
  committed_ = true;
  unregisterTemp(slot_);
  slot_ = -1;
  const fs::path dir = final_path_.parent_path();
  fsyncPath(dir.empty() ? fs::path(".") : dir, true);
}

void writeStreamAtomically(const fs::path& final_path,
                           const std::function<void(std::ostream&)>& write, bool binary) {
  AtomicFile file(final_path);
  std::ofstream out(file.path(), binary ? (std::ios::out | std::ios::binary) : std::ios::out);
  if (!out) {
    throw std::runtime_error("cannot create " + final_path.string() + " (temporary " +
                             file.path().string() + "): " + std::strerror(errno));
  }
  write(out);
  out.close();
  if (!out) throw std::runtime_error("write error on " + final_path.string());
  file.commit();
}

void writeTextAtomically(const fs::path& final_path, std::string_view text) {
  writeStreamAtomically(final_path, [&](std::ostream& out) {
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  });
}

void installInterruptCleanup() {
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction old{};
    ::sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // e.g. started under nohup: keep ignoring
    struct sigaction action{};
    action.sa_handler = removeTempsAndDie;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;
    ::sigaction(sig, &action, nullptr);
  }
}

}  // namespace smoothsim::io
