#include "core/choreography/routine_check.h"

#include "core/choreography/choreography.h"

#include "core/io/file_io.h"
#include "core/io/performance_io.h"

namespace meihua {

std::vector<PerformanceError> check_routine_jumps(const Performance& performance, std::string_view file_name,
                                                  std::string_view text) {
  std::vector<PerformanceError> errors;
  if (performance.routine.empty()) return errors;
  Performance copy = performance;
  const std::optional<Error> err = generate_timeline(copy);
  if (!err || err->routine_index() < 0 || static_cast<size_t>(err->routine_index()) >= performance.routine.size()) {
    return errors;
  }
  if (performance.routine[static_cast<size_t>(err->routine_index())].kind != RoutineItem::Kind::jump) return errors;
  PerformanceError e;
  e.file = std::string(file_name);
  e.pointer = "/routine/" + std::to_string(err->routine_index()) + "/v0";
  e.message = err->message;
  if (!text.empty()) {
    JsonPositionIndex index;
    if (!build_json_position_index(text, index)) e.position = index.find(e.pointer);
  }
  errors.push_back(std::move(e));
  return errors;
}

std::vector<PerformanceError> check_routine_jumps_of_file(const Performance& performance, const std::string& path) {
  if (performance.routine.empty()) return {};
  std::string text;
  // Read like the loader reads (a regular file only, never blocking on a FIFO); without
  // the text the error has no position.
  if (read_regular_file(path, kMaxPerformanceFileBytes, text)) text.clear();
  return check_routine_jumps(performance, path, text);
}

}  // namespace meihua
