// sphereflake diff: two image files compared pixel by pixel, every channel, as a gate a
// script can trust.

#include <cstdio>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/format.h"
#include "core/atomic_file.h"
#include "core/image_io.h"

namespace sphereflake::cli {
namespace {

std::string channels(int n) {
    return std::to_string(n) + (n == 1 ? " channel" : " channels");
}

void print_result(const DiffOptions& o, const ImageDifference& d, Verdict verdict) {
    const Tolerance& t = o.tolerance;
    if (d.channels_a != d.channels_b) {
        std::printf("%s vs %s: %s against %s: FAIL%s\n", o.a.c_str(), o.b.c_str(),
                    channels(d.channels_a).c_str(), channels(d.channels_b).c_str(),
                    o.difference.empty() ? "" : " (no difference picture: -o not written)");
        return;
    }
    std::string non_finite;
    if (d.non_finite)
        non_finite = ", " + std::to_string(d.non_finite) +
                     " of them NaN or infinite (first at (" + std::to_string(d.non_finite_x) +
                     ", " + std::to_string(d.non_finite_y) +
                     ")), the statistics are over the rest";
    const std::string psnr = d.non_finite ? "" : ", PSNR " + format_psnr(d.psnr) + " dB";
    std::printf(
        "%s vs %s: %llu of %llu pixels differ%s, %.4f%% over %s (%s%% allowed); mean %.6f, "
        "RMS %.6f%s, max %.4f at (%d, %d) channel %s",
        o.a.c_str(), o.b.c_str(), static_cast<unsigned long long>(d.differing),
        static_cast<unsigned long long>(d.pixels), non_finite.c_str(), d.failing_percent(),
        format_number(t.fail).c_str(), format_number(t.fail_percent).c_str(), d.mean_error,
        d.rms_error, psnr.c_str(), d.max_difference, d.max_x, d.max_y, d.max_channel.c_str());
    if (d.non_finite)
        std::printf(": FAIL (NaN or infinite pixels never pass)\n");
    else if (verdict == Verdict::kWarning)
        std::printf(": WARNING (%.4f%% over %s, %s%% allowed)\n", d.warning_percent(),
                    format_number(t.warn).c_str(), format_number(t.warn_percent).c_str());
    else if (verdict == Verdict::kFail && d.max_difference > t.hard_fail)
        std::printf(": FAIL (over --hard-fail %s)\n", format_number(t.hard_fail).c_str());
    else
        std::printf(": %s\n", verdict_name(verdict));
}

}  // namespace

int run_diff(DiffOptions& o) {
    // What cannot be an image is refused before anything is read or written.
    for (const auto& [name, path] : {std::pair{"A", &o.a}, std::pair{"B", &o.b}})
        if (const std::string problem = input_image_problem(*path); !problem.empty())
            throw UsageError(std::string(name) + ": " + problem);
    OutputFiles files;
    if (!o.difference.empty()) {
        try {
            check_image_path(o.difference);
        } catch (const ImageFileError& e) {
            throw UsageError(std::string("-o: ") + e.what());
        }
        for (const auto& [name, path] : {std::pair{"A", &o.a}, std::pair{"B", &o.b}})
            if (same_file(o.difference, *path))
                throw UsageError("-o: '" + o.difference + "' is also image " + name +
                                 "; name a different file for the difference");
        files.add("-o", o.difference);
    }
    ImageDifference d;
    try {
        d = compare_files(o.a, o.b, o.tolerance, &files, o.difference, o.only_if_different);
    } catch (const ImageInputError& e) {
        if (e.bad_input) throw UsageError(e.what());
        throw RuntimeFailure(e.what());
    } catch (const std::invalid_argument& e) {
        throw RuntimeFailure(e.what());
    }
    files.commit();
    const Verdict verdict = d.verdict(o.tolerance);
    print_result(o, d, verdict);
    return verdict == Verdict::kFail ? kExitDifferent : kExitOk;
}

}  // namespace sphereflake::cli
