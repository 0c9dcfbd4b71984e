#pragma once
// Every file the program writes goes through OutputFiles, so that readers only ever see the
// old file or the complete new one, and a run that writes several files changes all or none.
//
// The life of one run's outputs:
//   1. add() each target before any work: the target is checked (a regular file or nothing,
//      not read-only, not a link, not named twice, a name the file system takes) and its
//      temporary file is created beside it, which proves the directory takes new files.
//   2. write() each one into its temporary; every write, the fsync and the close are
//      checked, and `verify` reads the temporary back (libraries do not always report a
//      short write).
//   3. commit() renames every written temporary over its target, then syncs the folders.
// Temporaries left at any point (an exception, SIGINT, SIGTERM) are removed.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sphereflake {

/// A target refused before anything was written (bad input); the message names the flag,
/// the path and what is wrong with it.
struct OutputTargetError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// A write that failed at run time (full disk, I/O error); the message names the target.
struct OutputWriteError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Why `path` cannot be an output, or "" when it can. Symbolic links are refused rather
/// than written through: the rename would replace the link itself, and following it could
/// replace a file the user never named. Read-only files are refused whatever the user's
/// rights (root too), as are names longer than the file system allows.
std::string output_target_problem(const std::string& path);

/// True when `a` and `b` name one file: equal once made absolute and resolved, or one
/// inode (hard links).
bool same_file(const std::string& a, const std::string& b);

/// A temporary name beside `target`: hidden, at most 64 bytes whatever the target's length,
/// ending in the target's extension (so a library that picks a format by name still can).
std::string temporary_name_for(const std::string& target);

class OutputFiles {
  public:
    using Writer = std::function<void(const std::string& temporary)>;

    OutputFiles() = default;
    OutputFiles(const OutputFiles&) = delete;
    OutputFiles& operator=(const OutputFiles&) = delete;
    ~OutputFiles();  ///< removes every temporary not committed

    /// Checks `path` as the output of `flag` (e.g. "--stats") and creates its temporary.
    /// Throws OutputTargetError.
    void add(const std::string& flag, const std::string& path);

    /// Fills the temporary of `path` (added before) with `write`, syncs it, checks it is not
    /// empty and calls `verify` on it. Throws OutputWriteError naming `path`.
    void write(const std::string& path, const Writer& write, const Writer& verify = {});

    /// write() with the bytes of `text`, written and checked here.
    void write_text(const std::string& path, const std::string& text);

    /// Renames every written temporary over its target, then syncs their folders. Throws
    /// OutputWriteError. Targets added but never written are left as they were.
    void commit();

  private:
    struct Entry {
        std::string flag, target, temporary;
        int slot = -1;  ///< in the signal handler's table
        bool written = false;
    };
    Entry& entry(const std::string& path);
    std::vector<Entry> entries_;
};

/// A single output: add, write, commit.
void replace_file(const std::string& target, const OutputFiles::Writer& write,
                  const OutputFiles::Writer& verify = {});

/// replace_file() with the bytes of `text`.
void replace_file_with_text(const std::string& target, const std::string& text);

}  // namespace sphereflake
