#pragma once
// ODE set-up that every thread touching ODE needs.

namespace roombots::sim {

/// Initialises ODE once per process and this thread's collision data once per thread; every
/// Simulation calls it, so any thread may run simulations. ODE's errors and failed internal
/// assertions are thrown as roombots::Error (ODE would abort the process).
void ensureOdeThread();

}  // namespace roombots::sim
