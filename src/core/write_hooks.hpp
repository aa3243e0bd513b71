// Test hooks of the atomic writer (atomic_file.cpp), for crash tests only
// (tests/test_crash_safety.cpp): null in every normal run.
#pragma once

#include <string>

namespace proclod::write_hooks {

/// When set, write_file_atomic calls it after writing the first half of the
/// first part to the temporary file `temp` (before the rest, fsync and
/// rename): a test process kills itself or waits to be killed there.
extern void (*after_partial_write)(const std::string& temp);

}  // namespace proclod::write_hooks
