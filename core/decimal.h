#pragma once
// Numbers as people type them on a command line, read one way everywhere: plain decimal
// digits, nothing else. A leading zero is decimal ("016" is sixteen, not octal fourteen);
// signs, spaces, hexadecimal, infinities and NaN are refused, so that a value that was
// checked is exactly the value that is used.

#include <cstdint>
#include <optional>
#include <string_view>

namespace sphereflake {

/// The whole of `text` as a decimal whole number ("0", "16", "016"), or nothing: an empty
/// string, a sign, a space, a fraction, an exponent, "0x10" and values past 2^64 - 1.
std::optional<std::uint64_t> parse_decimal_whole(std::string_view text);

/// The whole of `text` as a finite, non-negative decimal real: digits with an optional
/// fraction and exponent ("0.5", ".5", "5.", "1e-3", "016"), or nothing: an empty string, a
/// sign, a space, "0x1p3", "inf", "nan", and values too large for a double.
std::optional<double> parse_decimal_real(std::string_view text);

}  // namespace sphereflake
