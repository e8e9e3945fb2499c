#include "sim/ode_thread.h"

#include "core/util/error.h"

#include <ode/ode.h>

#include <QString>
#include <cstdarg>
#include <cstdio>
#include <mutex>

namespace roombots::sim {

namespace {

// ODE reports errors and failed internal assertions (its exact LCP solver can meet a
// degenerate system) through handlers, and then aborts the process. Thrown as an Error
// instead, the problem ends the simulation that met it as a failed evaluation with ODE's
// message, and the process and the other simulations go on (the simulation's world is
// destroyed with it).
[[noreturn]] void throwOdeMessage(int number, const char* format, va_list args) {
    char text[512];
    std::vsnprintf(text, sizeof text, format, args);
    throw Error(QStringLiteral("ODE error %1: %2").arg(number).arg(QString::fromUtf8(text)));
}

}  // namespace

void ensureOdeThread() {
    static std::once_flag once;
    std::call_once(once, [] {
        dInitODE2(0);
        dSetErrorHandler(&throwOdeMessage);
        dSetDebugHandler(&throwOdeMessage);
    });
    thread_local bool allocated = false;
    if (!allocated) {
        dAllocateODEDataForThread(dAllocateMaskAll);
        allocated = true;
    }
}

}  // namespace roombots::sim
