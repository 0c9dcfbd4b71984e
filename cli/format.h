#pragma once
// Numbers as a person reads them in a summary.

#include <cstdint>
#include <string>

namespace sphereflake::cli {

/// 48427561 -> "48,427,561".
std::string format_count(std::uint64_t n);

/// Bytes in the largest binary unit that keeps the number at least 1: "369.5 MiB".
std::string format_bytes(std::uint64_t bytes);

/// A PSNR in dB with one decimal, "inf" for identical pictures, "n/a" where undefined.
std::string format_psnr(double psnr);

/// A tolerance as printed: "%g" of a fraction or percentage ("0.0627", "0.1").
std::string format_number(double value);

}  // namespace sphereflake::cli
