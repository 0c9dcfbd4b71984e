#pragma once
// Image libraries print on stderr (libpng's warnings, libtiff's and OpenImageIO's own
// lines); the project reports each failure in one line of its own with their reason folded
// in. CapturedStderr holds what they print while it lives.

#include <cstdio>
#include <string>

namespace sphereflake {

/// The first non-empty line of `text`, without surrounding blanks.
std::string first_line(const std::string& text);

/// Redirects file descriptor 2 to an unnamed temporary file until destroyed. The image code
/// that uses it runs on one thread; nothing else prints meanwhile.
class CapturedStderr {
  public:
    CapturedStderr();
    ~CapturedStderr();
    CapturedStderr(const CapturedStderr&) = delete;
    CapturedStderr& operator=(const CapturedStderr&) = delete;

    /// The first line printed so far, or "".
    std::string first_line_printed();

  private:
    std::FILE* file_ = nullptr;
    int saved_ = -1;
};

/// `reason` when it says something, else what the libraries printed, else `fallback`.
std::string library_reason(const std::string& reason, CapturedStderr& printed,
                           const std::string& fallback);

}  // namespace sphereflake
