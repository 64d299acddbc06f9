#pragma once
// Output files that appear complete or not at all, alone or as a set (a CSV and its JSON
// sidecar), and the removal of their temporaries on every error path and on SIGINT / SIGTERM.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace oilc {

/// The file a write to `path` replaces: `path` itself when it does not exist or is a regular
/// file, the final target when it is a symbolic link to a regular file (the link stays). Anything
/// else (a directory, a FIFO, a device, a socket, a dangling link) is refused with an InputError
/// naming `option` and saying why. Nothing is created.
std::string resolve_output_path(const std::string& path, const std::string& option = "--output");

/// Before any work: refuses a CSV path or its sidecar path CSV.json that resolve_output_path
/// would refuse.
void check_output_pair(const std::string& csv_path, const std::string& option = "--output");

/// Whether two paths name the same existing file (links followed, hard links included).
bool same_file(const std::string& a, const std::string& b);

/// Before any work: refuses (InputError naming `option`) an output path that is one of the input
/// paths, the same existing file also through a link: the command would replace what it reads.
/// Empty paths are skipped.
void refuse_output_over_input(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs,
                              const std::string& option = "--output");

/// A set of files committed together. `add` writes the content to a temporary file beside the
/// (resolved) target, flushes and fsyncs it; `commit` renames every temporary over its target.
/// If a write or a rename fails, no target is left replaced (targets renamed already are put
/// back from a hard link of their previous version; a file system without hard links loses
/// that fallback, only for a rename failing after the checks) and every temporary is removed; the
/// destructor removes the temporaries of an uncommitted set. Errors are InputErrors naming
/// `option` with the path and the reason. SIGINT and SIGTERM are held back during the renames.
class AtomicFileSet {
 public:
  explicit AtomicFileSet(std::string option = "--output");
  ~AtomicFileSet();
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;

  void add(const std::string& path, const std::function<void(std::ostream&)>& write);
  /// Adds a file written and flushed already (`written`, on the file system of `path`) as the new
  /// content of `path`: commit renames it over `path`; an uncommitted set removes it.
  void adopt(const std::string& path, const std::string& written);
  void commit();

 private:
  struct Entry {
    std::string target;  // resolved
    std::string tmp;
    int slot;  // in the table the signal handler cleans
  };
  void discard();
  std::string option_;
  std::vector<Entry> entries_;
  bool committed_ = false;
};

/// A folder of outputs that replace their previous versions together (`oilc report`): they are
/// written into a temporary folder inside `folder` (created with its parents if missing); SIGINT
/// and SIGTERM remove that temporary folder with what it holds (and `folder` if it was created
/// for this and is empty), as does the destructor of an uncommitted one. `commit` moves every
/// file the temporary folder holds over its namesake in `folder` as one AtomicFileSet (all or
/// none) and removes it. Files of `folder` it does not hold are not touched. InputError naming
/// `option` for a `folder` that is not a directory or cannot be created. One at a time.
class AtomicFolder {
 public:
  explicit AtomicFolder(std::string folder, std::string option = "--output");
  ~AtomicFolder();
  AtomicFolder(const AtomicFolder&) = delete;
  AtomicFolder& operator=(const AtomicFolder&) = delete;

  /// Where the outputs are written until the commit.
  const std::string& path() const { return staging_; }
  void commit();

 private:
  void discard();
  std::string folder_, staging_, option_;
  bool committed_ = false;
};

/// One file: an AtomicFileSet of one.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                           const std::string& option = "--output");

/// Installs handlers for SIGINT and SIGTERM (unless they are ignored) that remove the live
/// temporaries of every AtomicFileSet and end the process with status 128 + signal (130, 143).
/// The handler only calls unlink and _exit (async-signal-safe). Called once by `main`.
void install_temporary_file_cleanup();

}  // namespace oilc
