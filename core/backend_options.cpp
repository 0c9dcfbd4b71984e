#include "core/backend_options.h"

#include <stdexcept>

namespace sphereflake {

std::vector<BackendOption> split_backend_options(std::string_view backend,
                                                 std::string_view options,
                                                 std::string_view allowed) {
    std::vector<BackendOption> split;
    if (options.empty()) return split;
    const auto refuse = [&](const std::string& problem) {
        throw std::invalid_argument(std::string(backend) + ": " + problem + "; " +
                                    std::string(allowed));
    };
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = options.find(',', start);
        const std::string word(options.substr(start, comma - start));
        if (word.empty())
            refuse("an empty option in '" + std::string(options) +
                   "' (a leading, trailing or doubled comma)");
        const std::size_t equals = word.find('=');
        BackendOption option{word.substr(0, equals),
                             equals == std::string::npos ? "" : word.substr(equals + 1), word,
                             equals != std::string::npos};
        for (const BackendOption& earlier : split)
            if (earlier.name == option.name)
                refuse("option '" + option.name + "' is given twice ('" + earlier.word +
                       "' and '" + word + "')");
        split.push_back(std::move(option));
        if (comma == std::string_view::npos) return split;
        start = comma + 1;
    }
}

}  // namespace sphereflake
