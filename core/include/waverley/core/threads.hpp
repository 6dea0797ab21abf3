// The one rule for a requested worker-thread count: 0 means "as many as the hardware runs".
#pragma once

namespace waverley::core {

// `requested` when > 0, else std::thread::hardware_concurrency(), and never below 1 (the
// standard lets hardware_concurrency() return 0 when it cannot tell).
int resolve_threads(int requested);

}  // namespace waverley::core
