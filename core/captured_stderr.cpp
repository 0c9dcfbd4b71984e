#include "core/captured_stderr.h"

#include <unistd.h>

namespace sphereflake {

std::string first_line(const std::string& text) {
    const std::size_t begin = text.find_first_not_of(" \n\r\t");
    if (begin == std::string::npos) return "";
    std::size_t end = text.find_first_of("\n\r", begin);
    if (end == std::string::npos) end = text.size();
    while (end > begin && (text[end - 1] == ' ' || text[end - 1] == '\t')) --end;
    return text.substr(begin, end - begin);
}

CapturedStderr::CapturedStderr() {
    std::fflush(stderr);
    file_ = std::tmpfile();
    saved_ = file_ ? ::dup(STDERR_FILENO) : -1;
    if (saved_ >= 0) ::dup2(::fileno(file_), STDERR_FILENO);
}

CapturedStderr::~CapturedStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
        ::dup2(saved_, STDERR_FILENO);
        ::close(saved_);
    }
    if (file_) std::fclose(file_);
}

std::string CapturedStderr::first_line_printed() {
    if (!file_) return "";
    std::fflush(stderr);
    std::rewind(file_);
    char line[512] = {};
    while (std::fgets(line, sizeof line, file_))
        if (std::string text = first_line(line); !text.empty()) return text;
    return "";
}

std::string library_reason(const std::string& reason, CapturedStderr& printed,
                           const std::string& fallback) {
    if (std::string line = first_line(reason); !line.empty()) return line;
    if (std::string line = printed.first_line_printed(); !line.empty()) return line;
    return fallback;
}

}  // namespace sphereflake
