#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>
#include <system_error>

#include "core/temporary_registry.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

std::string in_quotes(const std::string& path) {
    return "'" + path + "'";
}

std::string reason(int error) {
    return std::strerror(error);
}

std::string directory_of(const std::string& path) {
    const fs::path parent = fs::path(path).parent_path();
    return parent.empty() ? "." : parent.string();
}

const char* kind_of(mode_t mode) {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISSOCK(mode)) return "a socket";
    if (S_ISLNK(mode)) return "a symbolic link";
    return "not a regular file";
}

std::string name_length_problem(const std::string& path, const std::string& dir) {
    const std::string name = fs::path(path).filename().string();
    const long limit = ::pathconf(dir.c_str(), _PC_NAME_MAX);
    if (limit > 0 && name.size() > static_cast<std::size_t>(limit))
        return "cannot write " + in_quotes(path) + ": the file name has " +
               std::to_string(name.size()) + " bytes, the file system allows " +
               std::to_string(limit);
    return "";
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
    std::error_code ea, eb;
    const fs::path ca = fs::weakly_canonical(fs::absolute(a), ea),
                   cb = fs::weakly_canonical(fs::absolute(b), eb);
    if (!ea && !eb && ca == cb) return true;
    std::error_code ee;
    return fs::equivalent(a, b, ee) && !ee;
}

namespace {

/// Flushes `path` to the disk and returns its size; throws the reason.
off_t sync_file(const std::string& path, int flags) {
    const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
    if (fd < 0) throw std::runtime_error(reason(errno));
    struct stat st {};
    const bool ok = ::fsync(fd) == 0 && ::fstat(fd, &st) == 0;
    const int error = errno;
    if (::close(fd) != 0 || !ok) throw std::runtime_error(reason(ok ? errno : error));
    return st.st_size;
}

void sync_directory(const std::string& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        throw OutputWriteError("cannot sync directory " + in_quotes(dir) + ": " +
                               reason(errno));
    // Some file systems cannot sync a directory (EINVAL); the rename stands there anyway.
    const bool ok = ::fsync(fd) == 0 || errno == EINVAL;
    const int error = errno;
    ::close(fd);
    if (!ok)
        throw OutputWriteError("cannot sync directory " + in_quotes(dir) + ": " +
                               reason(error));
}

void write_all(int fd, const std::string& text) {
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw std::runtime_error(n < 0 ? reason(errno) : "short write");
        done += static_cast<std::size_t>(n);
    }
}

/// Errors that say the system ran out of something, not that the user named a bad target:
/// a run that meets them is a failure at run time (exit 3), like a full disk during a write.
bool is_resource_error(int error) {
    return error == ENOSPC || error == EDQUOT || error == EIO || error == EMFILE ||
           error == ENFILE || error == ENOMEM || error == EFBIG;
}

/// The system's reason why writing `temporary` failed, where it can be told from outside
/// the library that wrote it (libraries often say only "could not write"): a full disk, a
/// full inode table, the file size limit. "" when none of them holds.
std::string system_write_reason(const std::string& temporary) {
    struct stat st {};
    const bool exists = ::stat(temporary.c_str(), &st) == 0;
    rlimit limit{};
    if (exists && ::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
        static_cast<rlim_t>(st.st_size) + (1 << 20) >= limit.rlim_cur)
        return reason(EFBIG) + " (the file size limit, ulimit -f, is " +
               std::to_string(limit.rlim_cur) + " bytes)";
    struct statvfs fs {};
    if (::statvfs(directory_of(temporary).c_str(), &fs) == 0) {
        // Root may still write into the blocks kept back for it.
        if ((::geteuid() == 0 ? fs.f_bfree : fs.f_bavail) == 0) return reason(ENOSPC);
        if (fs.f_files > 0 && fs.f_favail == 0) return reason(ENOSPC) + " (no free inodes)";
    }
    return "";
}

/// A library's message about `temporary` in the words of `target`: the user never named the
/// temporary, and "cannot write 'x': cannot write 'x': ..." says one thing twice.
std::string in_target_words(std::string message, const std::string& temporary,
                            const std::string& target) {
    for (const std::string& name : {temporary, fs::path(temporary).filename().string()})
        for (std::size_t at = message.find(name); !name.empty() && at != std::string::npos;
             at = message.find(name, at + target.size()))
            message.replace(at, name.size(), target);
    for (const std::string& echo : {"cannot write " + in_quotes(target) + ": ",
                                    "Could not open " + in_quotes(target) + ": ",
                                    "Could not open \"" + target + "\"", target + ": "})
        if (message.rfind(echo, 0) == 0 && message.size() > echo.size())
            message.erase(0, echo.size());
    return message;
}

}  // namespace

std::string output_target_problem(const std::string& path) {
    if (path.empty()) return "the path is empty";
    const std::string name = fs::path(path).filename().string();
    if (name.empty() || name == "." || name == "..")
        return in_quotes(path) + " names a directory, not a file";
    const std::string dir = directory_of(path);
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0) {
        if (S_ISLNK(st.st_mode))
            return in_quotes(path) +
                   " is a symbolic link; outputs are not written through links, name the "
                   "file it points to";
        if (!S_ISREG(st.st_mode))
            return in_quotes(path) + " is " + kind_of(st.st_mode) + ", not a regular file";
        if ((st.st_mode & 0222) == 0 || ::access(path.c_str(), W_OK) != 0)
            return in_quotes(path) + " is read-only";
    } else if (errno == ENAMETOOLONG) {
        const std::string problem = name_length_problem(path, dir);
        return problem.empty() ? "cannot write " + in_quotes(path) + ": " + reason(ENAMETOOLONG)
                               : problem;
    } else if (errno != ENOENT) {
        return "cannot write " + in_quotes(path) + ": " + reason(errno);
    }
    struct stat ds {};
    if (::stat(dir.c_str(), &ds) != 0)
        return "cannot write " + in_quotes(path) + ": directory " + in_quotes(dir) +
               (errno == ENOENT ? " does not exist" : ": " + reason(errno));
    if (!S_ISDIR(ds.st_mode))
        return "cannot write " + in_quotes(path) + ": " + in_quotes(dir) +
               " is not a directory";
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        return "cannot write " + in_quotes(path) + ": directory " + in_quotes(dir) +
               " is not writable";
    return name_length_problem(path, dir);
}

std::string temporary_name_for(const std::string& target) {
    static std::atomic<unsigned> counter{0};
    const fs::path path(target);
    const std::string name = path.filename().string();
    // A prefix of the name, cut before a UTF-8 continuation byte, says whose file it is.
    std::size_t keep = std::min<std::size_t>(name.size(), 24);
    while (keep > 0 && keep < name.size() && (name[keep] & 0xC0) == 0x80) --keep;
    std::string ext = path.extension().string();
    if (ext.size() > 8) ext.clear();
    const std::string temporary = "." + name.substr(0, keep) + ".tmp" +
                                  std::to_string(::getpid()) + "-" + std::to_string(counter++) +
                                  ext;
    return (path.parent_path() / temporary).string();
}

OutputFiles::~OutputFiles() {
    for (Entry& e : entries_) {
        if (e.temporary.empty()) continue;
        ::unlink(e.temporary.c_str());
        forget_temporary(e.slot);
    }
}

void OutputFiles::add(const std::string& flag, const std::string& path) {
    if (const std::string problem = output_target_problem(path); !problem.empty())
        throw OutputTargetError(flag + ": " + problem);
    for (const Entry& e : entries_)
        if (same_file(e.target, path))
            throw OutputTargetError(flag + ": " + in_quotes(path) + " is also the file of " +
                                    e.flag + " (" + in_quotes(e.target) +
                                    "); name a different file for each output");
    Entry e{flag, path, temporary_name_for(path)};
    try {
        e.slot = register_temporary(e.temporary);
    } catch (const std::exception& ex) {
        throw OutputTargetError(flag + ": " + ex.what());
    }
    const int fd = ::open(e.temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        const int error = errno;
        forget_temporary(e.slot);
        const std::string message = flag + ": cannot write " + in_quotes(path) +
                                    ": cannot create a file in " +
                                    in_quotes(directory_of(path)) + ": " + reason(error) +
                                    (error == ENOSPC ? " (no space or no free inodes)" : "");
        if (is_resource_error(error)) throw OutputWriteError(message);
        throw OutputTargetError(message);
    }
    ::close(fd);
    entries_.push_back(std::move(e));
}

OutputFiles::Entry& OutputFiles::entry(const std::string& path) {
    for (Entry& e : entries_)
        if (e.target == path) return e;
    throw std::logic_error("OutputFiles: " + in_quotes(path) + " was not added");
}

void OutputFiles::write(const std::string& path, const Writer& write, const Writer& verify) {
    Entry& e = entry(path);
    try {
        write(e.temporary);
        if (sync_file(e.temporary, O_RDONLY) == 0)
            throw std::runtime_error("nothing was written (is the disk full?)");
        if (verify) verify(e.temporary);
    } catch (const std::exception& ex) {
        const std::string system = system_write_reason(e.temporary);
        throw OutputWriteError(
            "cannot write " + in_quotes(path) + ": " +
            (system.empty() ? in_target_words(ex.what(), e.temporary, path) : system));
    }
    e.written = true;
}

void OutputFiles::write_text(const std::string& path, const std::string& text) {
    write(
        path,
        [&](const std::string& temporary) {
            const int fd = ::open(temporary.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
            if (fd < 0) throw std::runtime_error(reason(errno));
            try {
                write_all(fd, text);
            } catch (...) {
                ::close(fd);
                throw;
            }
            if (::close(fd) != 0) throw std::runtime_error(reason(errno));
        },
        [&](const std::string& temporary) {
            std::error_code error;
            if (fs::file_size(temporary, error) != text.size() || error)
                throw std::runtime_error("the file on disk is shorter than what was written");
        });
}

void OutputFiles::commit() {
    // From here on a stop signal no longer removes the temporaries: it waits until every
    // rename is done (or undone), so that its exit code never hides replaced files.
    defer_stop_signals();
    // Each existing target keeps a second name (a hard link) until every rename succeeded,
    // so that a rename failing half-way (a target turned into a directory meanwhile, an I/O
    // error) can put back the files already replaced.
    struct Replaced {
        Entry* entry;
        std::string backup;  ///< the old file's second name; "" when there was none
        int slot = -1;
        bool existed = true;
    };
    std::vector<Replaced> replaced;
    const auto drop_backups = [&] {
        for (Replaced& r : replaced)
            if (!r.backup.empty()) {
                ::unlink(r.backup.c_str());
                forget_temporary(r.slot);
            }
    };
    std::set<std::string> directories;
    for (Entry& e : entries_) {
        if (!e.written) continue;
        Replaced r{&e, temporary_name_for(e.target)};
        struct stat st {};
        r.existed = ::lstat(e.target.c_str(), &st) == 0;
        r.slot = register_temporary(r.backup);
        if (!r.existed || ::link(e.target.c_str(), r.backup.c_str()) != 0) {
            forget_temporary(r.slot);
            r.backup.clear();
        }
        if (::rename(e.temporary.c_str(), e.target.c_str()) != 0) {
            const int error = errno;
            if (!r.backup.empty()) {
                ::unlink(r.backup.c_str());
                forget_temporary(r.slot);
            }
            for (auto it = replaced.rbegin(); it != replaced.rend(); ++it) {
                if (!it->existed) {
                    ::unlink(it->entry->target.c_str());
                } else if (!it->backup.empty() &&
                           ::rename(it->backup.c_str(), it->entry->target.c_str()) == 0) {
                    forget_temporary(it->slot);
                    it->backup.clear();
                }
            }
            drop_backups();
            throw OutputWriteError("cannot write " + in_quotes(e.target) + ": " +
                                   reason(error) + "; no file was changed");
        }
        forget_temporary(e.slot);
        e.temporary.clear();
        directories.insert(directory_of(e.target));
        replaced.push_back(std::move(r));
    }
    drop_backups();
    for (const std::string& dir : directories) sync_directory(dir);
}

void replace_file(const std::string& target, const OutputFiles::Writer& write,
                  const OutputFiles::Writer& verify) {
    OutputFiles files;
    files.add("output", target);
    files.write(target, write, verify);
    files.commit();
}

void replace_file_with_text(const std::string& target, const std::string& text) {
    OutputFiles files;
    files.add("output", target);
    files.write_text(target, text);
    files.commit();
}

}  // namespace sphereflake
