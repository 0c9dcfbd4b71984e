#include "bench/bench_context.h"

#include <charconv>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>
#include <tbb/info.h>

#include "backends/common/isa.h"
#include "backends/embree/embree_backend.h"
#include "backends/registry.h"
#include "bench/bench_rays.h"
#include "commit_stamp.h"
#include "sphereflake_version.h"

namespace sphereflake::bench {

std::optional<int> parse_image_side(std::string_view value) {
    int side = 0;
    const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), side);
    if (error != std::errc{} || end != value.data() + value.size() || value.empty() ||
        value.front() == '-' || side < kMinImage || side > kMaxImage)
        return std::nullopt;
    return side;
}

namespace {

std::string isa_or_own(const std::string& spec, const Backend& backend) {
    const std::string isa = backend.isa();
    if (!isa.empty()) return isa;
    return spec.rfind("embree", 0) == 0 ? "its own (Embree picks its kernels at run time)"
                                        : "no run-time choice (compiled for the build's flags)";
}

/// "NAME, family F, model M" from the first CPU of /proc/cpuinfo (what lscpu shows as Model
/// name, CPU family and Model): machines differ, and every figure is quoted beside the CPU it
/// was measured on. The family is there because a virtual machine's name can be as vague as
/// "AMD EPYC", and model 2 of family 26 (Zen 5) is not model 2 of family 23.
std::string cpu_model() {
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string line, name, family, model;
    const auto value = [&] {
        const std::size_t start = line.find_first_not_of(" \t", line.find(':') + 1);
        return start == std::string::npos ? std::string() : line.substr(start);
    };
    while (std::getline(cpuinfo, line) && !line.empty() &&
           line.find(':') != std::string::npos) {
        if (line.rfind("model name", 0) == 0)
            name = value();
        else if (line.rfind("cpu family", 0) == 0)
            family = value();
        else if (line.rfind("model\t", 0) == 0)
            model = value();
    }
    if (name.empty()) return "unknown";
    if (!family.empty()) name += ", family " + family;
    return model.empty() ? name : name + ", model " + model;
}

}  // namespace

void add_run_context(int image_side, const std::vector<std::string>& specs) {
    const auto rays = [](std::uint64_t n) { return std::to_string(n); };
    const std::uint64_t pixels = std::uint64_t(image_side) * std::uint64_t(image_side);
    benchmark::AddCustomContext("sphereflake_version", SPHEREFLAKE_VERSION);
    benchmark::AddCustomContext("sphereflake_commit", SPHEREFLAKE_COMMIT);
    benchmark::AddCustomContext("sphereflake_build_type", SPHEREFLAKE_BUILD_TYPE);
    benchmark::AddCustomContext("sphereflake_compiler", SPHEREFLAKE_COMPILER);
    benchmark::AddCustomContext("embree_version", embree_version());
    benchmark::AddCustomContext("image_side", std::to_string(image_side));
    benchmark::AddCustomContext("rays_primary", rays(pixels * 4));  // 4 samples per pixel
    benchmark::AddCustomContext("rays_random", rays(pixels));
    benchmark::AddCustomContext("rays_shadow", "per level: the rays counter of each row");
    benchmark::AddCustomContext("cpu_model", cpu_model());
    benchmark::AddCustomContext("workers_all",
                                std::to_string(tbb::info::default_concurrency()));
    // The load average at the start is Google Benchmark's own "load_avg".
    benchmark::AddCustomContext("isa", std::string(isa_name(best_isa())));  // dispatch picks
    for (const std::string& spec : specs)
        if (spec.rfind("bruteforce", 0) != 0)
            benchmark::AddCustomContext("isa:" + spec, isa_or_own(spec, *create_backend(spec)));
}

void warm_up() {
    const std::vector<Ray> set = random_rays(1 << 14, 1);
    for (const BackendInfo& info : backend_registry()) {
        if (info.key.rfind("bruteforce", 0) == 0) continue;
        const std::unique_ptr<Backend> backend = create_backend(info.key);
        backend->build(3);
        trace(*backend, set, false, tbb::info::default_concurrency(), false);
    }
}

}  // namespace sphereflake::bench
