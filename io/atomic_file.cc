#include "io/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "model/errors.h"

namespace oilc {
namespace {

// The live temporaries, for the signal handler: a fixed table of C strings. A slot is reserved
// (1) while its path is copied in and live (2) once the handler may unlink it. The handler reads
// only lock-free atomics and the strings of live slots.
constexpr int kSlots = 32;
constexpr size_t kPathBytes = 4096;
char g_paths[kSlots][kPathBytes];
std::atomic<int> g_state[kSlots];
std::atomic<int> g_committing{0};  // commits in progress: signals wait until they are done
std::atomic<int> g_pending{0};     // a signal that arrived during a commit
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

// The staging folder of the live AtomicFolder (one at a time): an open descriptor and its path,
// and the folder the AtomicFolder created (removed too when empty), for the signal handler.
std::atomic<int> g_folder_fd{-1};
char g_folder_path[kPathBytes];
char g_created_path[kPathBytes];

// Removes the staging folder and what it holds with async-signal-safe calls only (getdents64,
// unlinkat, lseek, rmdir); a folder a pass empties is read again until nothing is left.
void remove_staging_folder() {
  const int fd = g_folder_fd.load();
  if (fd < 0) return;
  alignas(8) static char buffer[8192];
  for (int pass = 0; pass < 64; ++pass) {
    ::lseek(fd, 0, SEEK_SET);
    bool any = false;
    for (;;) {
      const ssize_t n = ::getdents64(fd, buffer, sizeof buffer);
      if (n <= 0) break;
      for (ssize_t at = 0; at < n;) {
        const auto* d = reinterpret_cast<const struct dirent64*>(buffer + at);
        at += d->d_reclen;
        const char* name = d->d_name;
        if (name[0] == '.' && (name[1] == '\0' || (name[1] == '.' && name[2] == '\0'))) continue;
        any = true;
        if (::unlinkat(fd, name, 0) != 0) ::unlinkat(fd, name, AT_REMOVEDIR);
      }
    }
    if (!any) break;
  }
  ::rmdir(g_folder_path);
  if (g_created_path[0] != '\0') ::rmdir(g_created_path);
}

void unlink_live_temporaries() {
  for (int i = 0; i < kSlots; ++i) {
    if (g_state[i].load() == 2) ::unlink(g_paths[i]);
  }
  remove_staging_folder();
}

extern "C" void on_terminating_signal(int sig) {
  if (g_committing.load() > 0) {  // the renames finish first, then the process ends
    g_pending.store(sig);
    return;
  }
  unlink_live_temporaries();
  ::_exit(128 + sig);
}

// -1 when the table is full or the path too long: the temporary is then still removed on
// every error path, only not by the signal handler.
int register_temporary(const std::string& path) {
  if (path.size() >= kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_state[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
      g_state[i].store(2);
      return i;
    }
  }
  return -1;
}

void release_temporary(int slot) {
  if (slot >= 0) g_state[slot].store(0);
}

void end_commit() {
  if (g_committing.fetch_sub(1) == 1) {
    const int sig = g_pending.exchange(0);
    if (sig != 0) {
      unlink_live_temporaries();
      ::_exit(128 + sig);
    }
  }
}

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string reason() { return std::strerror(errno); }

std::string directory_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// Mode bits of an existing regular target, or -1.
int existing_mode(const std::string& target) {
  struct stat st;
  if (::lstat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return static_cast<int>(st.st_mode & 07777);
  return -1;
}

}  // namespace

std::string resolve_output_path(const std::string& path, const std::string& option) {
  if (path.empty()) throw InputError(option, "the output path is empty");
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return path;
    throw InputError(option, "cannot inspect '" + path + "': " + reason());
  }
  if (S_ISREG(st.st_mode)) return path;
  if (S_ISLNK(st.st_mode)) {
    struct stat target;
    if (::stat(path.c_str(), &target) != 0) {
      throw InputError(option, "'" + path + "' is a symbolic link whose target cannot be used (" + reason() +
                                   "); refusing to write through it");
    }
    if (!S_ISREG(target.st_mode)) {
      throw InputError(option, "'" + path + "' is a symbolic link to " + kind_of(target.st_mode) +
                                   ", not to a regular file; refusing to write through it");
    }
    char* resolved = ::realpath(path.c_str(), nullptr);
    if (resolved == nullptr) throw InputError(option, "cannot resolve the link '" + path + "': " + reason());
    std::string out(resolved);
    std::free(resolved);
    return out;
  }
  throw InputError(option, "'" + path + "' exists and is " + kind_of(st.st_mode) +
                               ", not a regular file; refusing to replace it");
}

void check_output_pair(const std::string& csv_path, const std::string& option) {
  resolve_output_path(csv_path, option);
  resolve_output_path(csv_path + ".json", option);
}

AtomicFileSet::AtomicFileSet(std::string option) : option_(std::move(option)) {}

AtomicFileSet::~AtomicFileSet() {
  if (!committed_) discard();
}

void AtomicFileSet::discard() {
  for (const Entry& e : entries_) {
    ::unlink(e.tmp.c_str());
    release_temporary(e.slot);
  }
  entries_.clear();
}

void AtomicFileSet::add(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (committed_) throw std::logic_error("AtomicFileSet::add after commit");
  const std::string target = resolve_output_path(path, option_);
  for (const Entry& e : entries_) {
    if (e.target == target) throw InputError(option_, "'" + path + "' is the same file as another output");
  }
  Entry e{target, target + ".tmp." + std::to_string(::getpid()), -1};
  e.slot = register_temporary(e.tmp);  // before the file exists, so that no moment is unguarded
  try {
    ::unlink(e.tmp.c_str());  // a leftover of an earlier process with the same id
    {
      std::ofstream out(e.tmp, std::ios::binary | std::ios::trunc);
      if (!out) {
        throw InputError(option_, "cannot create a temporary file beside '" + target + "': " + reason());
      }
      write(out);
      out.flush();
      if (!out) throw InputError(option_, "writing '" + e.tmp + "' failed: " + reason());
    }
    const int fd = ::open(e.tmp.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(option_, "cannot reopen '" + e.tmp + "': " + reason());
    const int mode = existing_mode(target);
    const bool ok = (mode < 0 || ::fchmod(fd, static_cast<mode_t>(mode)) == 0) && ::fsync(fd) == 0;
    const std::string why = ok ? "" : reason();
    ::close(fd);
    if (!ok) throw InputError(option_, "cannot flush '" + e.tmp + "' to disk: " + why);
  } catch (...) {
    ::unlink(e.tmp.c_str());
    release_temporary(e.slot);
    throw;
  }
  entries_.push_back(e);
}

void AtomicFileSet::adopt(const std::string& path, const std::string& written) {
  if (committed_) throw std::logic_error("AtomicFileSet::adopt after commit");
  const std::string target = resolve_output_path(path, option_);
  for (const Entry& e : entries_) {
    if (e.target == target) throw InputError(option_, "'" + path + "' is the same file as another output");
  }
  const int mode = existing_mode(target);
  if (mode >= 0 && ::chmod(written.c_str(), static_cast<mode_t>(mode)) != 0) {
    throw InputError(option_, "cannot set the mode of '" + written + "': " + reason());
  }
  entries_.push_back(Entry{target, written, register_temporary(written)});
}

void AtomicFileSet::commit() {
  if (committed_) return;
  // The targets were checked by add; check again that none became a directory, FIFO, ...
  for (const Entry& e : entries_) {
    try {
      if (resolve_output_path(e.target, option_) != e.target) {
        throw InputError(option_, "'" + e.target + "' became a symbolic link while it was written");
      }
    } catch (...) {
      discard();
      throw;
    }
  }
  g_committing.fetch_add(1);
  // Hard links to the previous versions, so that an interrupted set can be put back.
  const std::string pid = std::to_string(::getpid());
  std::vector<std::string> backups(entries_.size());
  std::vector<bool> existed(entries_.size(), false);
  for (size_t i = 0; i < entries_.size(); ++i) {
    existed[i] = existing_mode(entries_[i].target) >= 0;
    if (!existed[i]) continue;
    const std::string b = entries_[i].target + ".old." + pid;
    ::unlink(b.c_str());
    if (::link(entries_[i].target.c_str(), b.c_str()) == 0) backups[i] = b;
  }
  for (size_t i = 0; i < entries_.size(); ++i) {
    if (std::rename(entries_[i].tmp.c_str(), entries_[i].target.c_str()) == 0) continue;
    const std::string why = reason();
    for (size_t j = 0; j < i; ++j) {  // put back what was replaced already
      if (!backups[j].empty()) {
        std::rename(backups[j].c_str(), entries_[j].target.c_str());
      } else if (!existed[j]) {
        ::unlink(entries_[j].target.c_str());
      }
    }
    for (const std::string& b : backups) {
      if (!b.empty()) ::unlink(b.c_str());
    }
    const std::string target = entries_[i].target;
    for (size_t j = 0; j < i; ++j) release_temporary(entries_[j].slot);
    entries_.erase(entries_.begin(), entries_.begin() + static_cast<long>(i));
    discard();
    end_commit();
    throw InputError(option_, "cannot replace '" + target + "': " + why + "; no output was replaced");
  }
  for (const std::string& b : backups) {
    if (!b.empty()) ::unlink(b.c_str());
  }
  std::set<std::string> dirs;
  for (const Entry& e : entries_) dirs.insert(directory_of(e.target));
  for (const std::string& d : dirs) {  // make the renames durable; best effort
    const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  }
  for (const Entry& e : entries_) release_temporary(e.slot);
  entries_.clear();
  committed_ = true;
  end_commit();
}

namespace {

// mkdir -p; whether the last level was created here.
bool make_folder(const std::string& folder, const std::string& option) {
  std::string partial;
  bool created = false;
  for (size_t i = 0; i <= folder.size(); ++i) {
    if (i == folder.size() || folder[i] == '/') {
      if (!partial.empty()) {
        if (::mkdir(partial.c_str(), 0755) == 0) {
          created = true;
        } else if (errno != EEXIST) {
          throw InputError(option, "cannot create '" + partial + "': " + reason());
        }
      }
    }
    if (i < folder.size()) partial += folder[i];
  }
  struct stat st;
  if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw InputError(option, "'" + folder + "' is not a directory");
  }
  return created;
}

}  // namespace

AtomicFolder::AtomicFolder(std::string folder, std::string option)
    : folder_(std::move(folder)), option_(std::move(option)) {
  if (folder_.empty()) throw InputError(option_, "the output folder is empty");
  if (g_folder_fd.load() >= 0) throw std::logic_error("AtomicFolder: one at a time");
  const bool created = make_folder(folder_, option_);
  staging_ = folder_ + "/.oilc-staging." + std::to_string(::getpid());
  if (staging_.size() >= kPathBytes) throw InputError(option_, "the output folder's path is too long");
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);  // a leftover of an earlier process with the same id
  if (::mkdir(staging_.c_str(), 0755) != 0) {
    const std::string why = reason();
    if (created) ::rmdir(folder_.c_str());
    throw InputError(option_, "cannot create a temporary folder in '" + folder_ + "': " + why);
  }
  std::memcpy(g_folder_path, staging_.c_str(), staging_.size() + 1);
  g_created_path[0] = '\0';
  if (created && folder_.size() < kPathBytes)
    std::memcpy(g_created_path, folder_.c_str(), folder_.size() + 1);
  const int fd = ::open(staging_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    const std::string why = reason();
    discard();
    throw InputError(option_, "cannot open the temporary folder '" + staging_ + "': " + why);
  }
  g_folder_fd.store(fd);
}

AtomicFolder::~AtomicFolder() {
  if (!committed_) discard();
}

void AtomicFolder::discard() {
  const int fd = g_folder_fd.exchange(-1);
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
  if (g_created_path[0] != '\0') ::rmdir(g_created_path);
  g_created_path[0] = '\0';
  if (fd >= 0) ::close(fd);
}

void AtomicFolder::commit() {
  if (committed_) return;
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(staging_)) {
    if (!e.is_regular_file()) {
      throw InputError(option_, "the temporary folder '" + staging_ + "' holds '" + e.path().string() +
                                    "', which is not a file");
    }
    names.push_back(e.path().filename().string());
  }
  {
    AtomicFileSet files(option_);
    for (const std::string& name : names) files.adopt(folder_ + "/" + name, staging_ + "/" + name);
    files.commit();  // all or none; signals are held back during the renames
  }
  const int fd = g_folder_fd.exchange(-1);
  ::rmdir(staging_.c_str());
  g_created_path[0] = '\0';
  if (fd >= 0) ::close(fd);
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                           const std::string& option) {
  AtomicFileSet files(option);
  files.add(path, write);
  files.commit();
}

void install_temporary_file_cleanup() {
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction old;
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // e.g. nohup
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_terminating_signal;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);
    sigaddset(&sa.sa_mask, SIGTERM);
    ::sigaction(sig, &sa, nullptr);
  }
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

void refuse_output_over_input(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs,
                              const std::string& option) {
  for (const std::string& out : outputs) {
    for (const std::string& in : inputs) {
      if (!out.empty() && !in.empty() && same_file(out, in)) {
        throw InputError(option,
                         "'" + out + "' is the input '" + in +
                             "': writing it would replace what the command reads; choose another output");
      }
    }
  }
}

}  // namespace oilc
