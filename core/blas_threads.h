#pragma once
// Debian's OpenImageIO (in the image module, core/image_codec.h) links OpenCV, which links a
// BLAS; with OpenBLAS (the usual alternative) loading it starts one BLAS worker thread per
// extra core, and each busy-waits (sched_yield) for a while before it sleeps. On 2 cores that
// took a core from the first ~0.1 s of every run: a level-6 render with 2 threads measured
// 0.124-0.140 s, and 0.092-0.106 s with OPENBLAS_NUM_THREADS=1 (docs/scale.md). Nothing here
// calls BLAS.

namespace sphereflake {

/// Stops OpenBLAS's worker threads if OpenBLAS is loaded (its exported
/// blas_thread_shutdown_, which a later BLAS call would undo by starting them again); does
/// nothing with any other BLAS or none. `library`: a dlopen handle whose dependencies are
/// searched (the image module, loaded privately), or null for the program's own.
void stop_idle_blas_threads(void* library = nullptr);

}  // namespace sphereflake
