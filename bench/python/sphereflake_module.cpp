// The Python module `sphereflake`: a backend built by key with options, rays traced from NumPy
// arrays (closest hit, occlusion, the walk's counters), a render to a NumPy image and the
// stats as a dict, for sweeps driven from Python (docs/python.md). Rays are converted batch by
// batch inside the parallel loop, straight from the arrays, so the module adds no pass over
// them; the GIL is released while they are traced.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "backends/registry.h"
#include "core/scene.h"
#include "core/scene_renderer.h"
#include "sphereflake_version.h"

namespace py = pybind11;

namespace sphereflake {
namespace {

/// Rays handed to the renderer's backends a batch at a time, as render and the bench do.
constexpr std::size_t kBatch = 1024;

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// N rays as arrays: origins and directions (N x 3; directions of unit length), optional
/// segment ends tfar (N); checked once, read batch by batch.
struct RayArrays {
    const double* origins;
    const double* directions;
    const double* tfar = nullptr;
    std::size_t n;

    RayArrays(const Doubles& o, const Doubles& d, const std::optional<Doubles>& t) {
        if (o.ndim() != 2 || o.shape(1) != 3 || d.ndim() != 2 || d.shape(1) != 3 ||
            o.shape(0) != d.shape(0))
            throw py::value_error("origins and directions must both be N x 3 arrays");
        n = static_cast<std::size_t>(o.shape(0));
        origins = o.data(), directions = d.data();
        if (t) {
            if (t->ndim() != 1 || static_cast<std::size_t>(t->shape(0)) != n)
                throw py::value_error("tfar must be an array of N distances");
            tfar = t->data();
        }
    }
    /// Rays [b, b + count) into `out`.
    void batch(std::size_t b, std::size_t count, Ray* out) const {
        for (std::size_t k = 0; k < count; ++k) {
            const double* o = origins + 3 * (b + k);
            const double* d = directions + 3 * (b + k);
            out[k] = Ray{{o[0], o[1], o[2]}, {d[0], d[1], d[2]}};
            if (tfar) out[k].tfar = tfar[b + k];
        }
    }
};

/// `body(b, count)` for every batch of `n`, on `threads` threads (0: all), without the GIL.
template <typename Body>
void in_batches(std::size_t n, int threads, Body&& body) {
    py::gil_scoped_release unlocked;
    tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
    arena.execute([&] {
        tbb::parallel_for(std::size_t(0), n, kBatch,
                          [&](std::size_t b) { body(b, std::min(kBatch, n - b)); });
    });
}

py::dict counts_dict(const TraversalCounts& c) {
    py::dict d;
    // What Embree's own walk (embree-user) does not count is None, not 0.
    const auto walk = [&](std::uint64_t v) {
        return c.walk_counted ? py::object(py::int_(v)) : py::none();
    };
    d["rays"] = c.rays, d["nodes"] = walk(c.nodes), d["bound_tests"] = walk(c.bound_tests);
    d["sphere_tests"] = c.sphere_tests, d["packets"] = c.packets;
    d["packet_nodes"] = c.packet_nodes;
    return d;
}

const Scene& scene_named(const std::string& name) {
    const Scene* scene = find_scene(name);
    if (!scene)
        throw py::value_error("scene '" + name + "' is not one of " +
                              std::string(scene_names()));
    return *scene;
}

/// A backend built at one level of one scene's flake.
class PyBackend {
  public:
    PyBackend(const std::string& spec, int level, const std::string& scene) : spec_(spec) {
        if (const std::string error = check_backend_spec(spec); !error.empty())
            throw py::value_error(error);
        if (level < 1) throw py::value_error("level must be 1 or more");
        if (const std::string error = level_refusal(spec, level); !error.empty())
            throw py::value_error(error);
        backend_ = create_backend(spec);
        const Placement placement = scene_named(scene).placement;
        py::gil_scoped_release unlocked;
        backend_->build(level, placement);
    }

    /// Closest hits: t (inf for a miss), sphere (-1 for a miss), normal (N x 3).
    py::dict intersect(const Doubles& o, const Doubles& d, const std::optional<Doubles>& t,
                       int threads) const {
        const RayArrays rays(o, d, t);
        py::array_t<double> t_out(static_cast<py::ssize_t>(rays.n));
        py::array_t<std::int64_t> sphere(static_cast<py::ssize_t>(rays.n));
        py::array_t<double> normal({static_cast<py::ssize_t>(rays.n), py::ssize_t(3)});
        double *tp = t_out.mutable_data(), *np = normal.mutable_data();
        std::int64_t* sp = sphere.mutable_data();
        in_batches(rays.n, threads, [&](std::size_t b, std::size_t count) {
            Ray batch[kBatch];
            Hit hits[kBatch];
            rays.batch(b, count, batch);
            backend_->intersect(std::span(batch, count), std::span(hits, count));
            for (std::size_t k = 0; k < count; ++k) {
                tp[b + k] = hits[k].t;
                sp[b + k] = hits[k].hit() ? static_cast<std::int64_t>(hits[k].sphere) : -1;
                for (int c = 0; c < 3; ++c) np[3 * (b + k) + c] = hits[k].normal[c];
            }
        });
        py::dict out;
        out["t"] = t_out, out["sphere"] = sphere, out["normal"] = normal;
        return out;
    }

    /// True where anything lies on the ray's segment.
    py::array_t<bool> occluded(const Doubles& o, const Doubles& d,
                               const std::optional<Doubles>& t, int threads) const {
        const RayArrays rays(o, d, t);
        py::array_t<bool> out(static_cast<py::ssize_t>(rays.n));
        bool* op = out.mutable_data();
        in_batches(rays.n, threads, [&](std::size_t b, std::size_t count) {
            Ray batch[kBatch];
            std::uint8_t blocked[kBatch];
            rays.batch(b, count, batch);
            backend_->occluded(std::span(batch, count), std::span(blocked, count));
            for (std::size_t k = 0; k < count; ++k) op[b + k] = blocked[k] != 0;
        });
        return out;
    }

    /// The walk's work on these rays (docs/layouts.md, "Counters"); None where the backend
    /// does not count (Embree).
    py::object count(const Doubles& o, const Doubles& d, bool any_hit,
                     const std::optional<Doubles>& t) const {
        if (!backend_->count_traversal({}, any_hit)) return py::none();
        const RayArrays rays(o, d, t);
        std::mutex mutex;
        TraversalCounts total;
        in_batches(rays.n, 0, [&](std::size_t b, std::size_t count) {
            Ray batch[kBatch];
            rays.batch(b, count, batch);
            const auto c = backend_->count_traversal(std::span(batch, count), any_hit);
            std::lock_guard lock(mutex);
            total += *c;
        });
        return counts_dict(total);
    }

    py::dict stats() const {
        const BuildStats& s = backend_->stats();
        py::dict d;
        d["backend"] = spec_, d["isa"] = backend_->isa();
        d["spheres"] = s.sphere_count, d["nodes"] = s.node_count;
        d["memory_bytes"] = s.memory_bytes, d["build_seconds"] = s.build_seconds;
        d["bytes_per_sphere"] = double(s.memory_bytes) / double(s.sphere_count);
        return d;
    }

    const Backend& backend() const { return *backend_; }

  private:
    std::string spec_;
    std::unique_ptr<Backend> backend_;
};

/// A render of `scene` with `backend`: the image (height x width, or x 3 for colour; the
/// linear mean of each pixel) and the stats.
py::tuple render_to_arrays(const PyBackend& backend, const std::string& scene_name, int width,
                           int height, int spp, int threads) {
    const Scene& scene = scene_named(scene_name);
    if (width < 1 || height < 1) throw py::value_error("width and height must be 1 or more");
    RenderResult result;
    {
        py::gil_scoped_release unlocked;
        tbb::global_control limit(
            tbb::global_control::max_allowed_parallelism,
            static_cast<std::size_t>(threads > 0 ? threads : tbb::info::default_concurrency()));
        result = render_scene(backend.backend(), scene, View{width, height, spp});
    }
    const Image& image = result.image;
    std::vector<py::ssize_t> shape = {image.height, image.width};
    if (image.channels > 1) shape.push_back(image.channels);
    py::array_t<double> pixels(shape);
    std::copy(image.mean.begin(), image.mean.end(), pixels.mutable_data());
    py::dict stats = backend.stats();
    const RenderStats& r = result.stats;
    stats["scene"] = scene_name, stats["width"] = width, stats["height"] = height;
    stats["spp"] = spp, stats["render_seconds"] = r.render_seconds;
    stats["rays"] = r.rays(), stats["primary_rays"] = r.primary_rays;
    stats["shadow_rays"] = r.shadow_rays, stats["reflected_rays"] = r.reflected_rays;
    stats["mrays_per_second"] = r.mrays_per_second();
    if (scene.corner_rays) {  // the keys of render --stats' phase_thread_seconds
        py::dict phases;
        phases["eye"] = r.phases.eye, phases["reflected"] = r.phases.reflected;
        phases["shadow_from_spheres"] = r.phases.shadow_from_spheres;
        phases["shadow_from_floor"] = r.phases.shadow_from_floor;
        phases["renderer"] = r.phases.renderer;
        stats["phase_thread_seconds"] = phases;
    }
    return py::make_tuple(pixels, stats);
}

}  // namespace
}  // namespace sphereflake

PYBIND11_MODULE(sphereflake, m) {
    using namespace sphereflake;
    m.doc() = "The sphereflake backends from Python: build by key, trace NumPy rays, render.";
    m.attr("__version__") = SPHEREFLAKE_VERSION;
    m.def(
        "backends",
        [] {
            std::vector<std::string> keys;
            for (const BackendInfo& info : backend_registry()) keys.push_back(info.key);
            return keys;
        },
        "Every backend key, the default first.");
    py::class_<PyBackend>(m, "Backend")
        .def(py::init<const std::string&, int, const std::string&>(), py::arg("spec"),
             py::arg("level"), py::arg("scene") = "2005",
             "Builds backend SPEC (KEY[:options], as on the command line) at LEVEL of the "
             "scene's flake ('2005' or 'balls').")
        .def("intersect", &PyBackend::intersect, py::arg("origins"), py::arg("directions"),
             py::arg("tfar") = py::none(), py::arg("threads") = 0,
             "Closest hits of N rays: dict of t (inf: miss), sphere (-1: miss), normal.")
        .def("occluded", &PyBackend::occluded, py::arg("origins"), py::arg("directions"),
             py::arg("tfar") = py::none(), py::arg("threads") = 0,
             "True where anything lies on each ray's segment.")
        .def("count", &PyBackend::count, py::arg("origins"), py::arg("directions"),
             py::arg("any_hit") = false, py::arg("tfar") = py::none(),
             "The walk's counters over the rays (docs/layouts.md): None for embree-spheres; "
             "embree-user counts sphere tests only (nodes, bound_tests None).")
        .def_property_readonly("stats", &PyBackend::stats, "The structure: dict.");
    m.def("render", &render_to_arrays, py::arg("backend"), py::arg("scene") = "2005",
          py::arg("width") = 256, py::arg("height") = 256, py::arg("spp") = 4,
          py::arg("threads") = 0, "Renders the scene: (image as a float64 array, stats dict).");
}
