#pragma once
// Writing a file so that readers only ever see the old file or the complete new one.

#include <functional>
#include <string>

namespace sphereflake {

/// Calls `write(temporary)` with a fresh path beside `target` (same directory, same
/// extension, hidden name), then renames it over `target`. If `write` throws, or the rename
/// fails, the temporary is removed and `target` is left as it was. Throws std::runtime_error
/// naming `target` when the rename fails.
void replace_file(const std::string& target,
                  const std::function<void(const std::string& temporary)>& write);

/// replace_file() with the text `content`.
void replace_file_with_text(const std::string& target, const std::string& content);

}  // namespace sphereflake
