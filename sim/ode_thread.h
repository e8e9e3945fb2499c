#pragma once
// ODE set-up that every thread touching ODE needs.

namespace roombots::sim {

/// Initialises ODE once per process and this thread's collision data once per thread; every
/// Simulation calls it, so any thread may run simulations.
void ensureOdeThread();

}  // namespace roombots::sim
