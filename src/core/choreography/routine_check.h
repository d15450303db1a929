// meihua core: checks of a loaded performance's routine that the file's own checks do
// not make. A routine's jumps are only known to be reachable once the routine is planned
// (the distance and rise come from the poses at take-off and landing), so a file whose
// keys are fine can still hold a jump that its v0 cannot make; `meihua validate` and
// `meihua export` both refuse it with the lines this check gives.
#pragma once

#include "core/io/performance_io.h"

#include <string>
#include <string_view>
#include <vector>

namespace meihua {

// Plans the routine on a copy (generate_timeline; the performance is not changed) and
// reports a jump item it cannot perform (out of reach at its v0, or an arc that would
// land against the pole) as `file:line:col: /routine/i/v0: jump from ... least v0 ...`.
// `text` is the file's text (for the line:col; empty gives no position). Empty when every
// jump works or the routine is empty; a failure of any other item is left to the keys'
// own checks (the keys are what is played and exported).
std::vector<PerformanceError> check_routine_jumps(const Performance& performance, std::string_view file_name,
                                                  std::string_view text = {});
// The same for a performance loaded from `path` (read again for the positions).
std::vector<PerformanceError> check_routine_jumps_of_file(const Performance& performance, const std::string& path);

}  // namespace meihua
