#include "core/decimal.h"

#include <charconv>
#include <cmath>

namespace sphereflake {
namespace {

bool is_digit(char c) {
    return c >= '0' && c <= '9';
}

/// How many digits `text` starts with from `at`.
std::size_t digits_from(std::string_view text, std::size_t at) {
    std::size_t end = at;
    while (end < text.size() && is_digit(text[end])) ++end;
    return end - at;
}

}  // namespace

std::optional<std::uint64_t> parse_decimal_whole(std::string_view text) {
    if (text.empty() || digits_from(text, 0) != text.size()) return std::nullopt;
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
    return value;
}

std::optional<double> parse_decimal_real(std::string_view text) {
    // The grammar is checked here; from_chars would also take "inf", "nan" and a sign.
    const std::size_t whole = digits_from(text, 0);
    std::size_t at = whole, fraction = 0;
    if (at < text.size() && text[at] == '.') {
        fraction = digits_from(text, at + 1);
        at += 1 + fraction;
    }
    if (whole + fraction == 0) return std::nullopt;
    if (at < text.size() && (text[at] == 'e' || text[at] == 'E')) {
        std::size_t exponent_at = at + 1;
        if (exponent_at < text.size() && (text[exponent_at] == '+' || text[exponent_at] == '-'))
            ++exponent_at;
        const std::size_t exponent = digits_from(text, exponent_at);
        if (exponent == 0) return std::nullopt;
        at = exponent_at + exponent;
    }
    if (at != text.size()) return std::nullopt;
    double value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value,
                                              std::chars_format::general);
    if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
        return std::nullopt;
    return value;
}

}  // namespace sphereflake
