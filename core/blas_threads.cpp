#include "core/blas_threads.h"

#include <dlfcn.h>

namespace sphereflake {

void stop_idle_blas_threads(void* library) {
    // Looked up, not linked: the program must run with any BLAS, or with none loaded.
    using Shutdown = int (*)();
    if (auto shutdown = reinterpret_cast<Shutdown>(
            dlsym(library ? library : RTLD_DEFAULT, "blas_thread_shutdown_")))
        shutdown();
}

}  // namespace sphereflake
