#include "sim/ode_thread.h"

#include <ode/ode.h>

#include <mutex>

namespace roombots::sim {

void ensureOdeThread() {
    static std::once_flag once;
    std::call_once(once, [] { dInitODE2(0); });
    thread_local bool allocated = false;
    if (!allocated) {
        dAllocateODEDataForThread(dAllocateMaskAll);
        allocated = true;
    }
}

}  // namespace roombots::sim
