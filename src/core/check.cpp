#include "core/check.h"

#include <cstdio>
#include <cstdlib>

namespace meihua {

void check_failed(const char* condition, const char* file, int line, const std::string& message) {
  std::fprintf(stderr, "meihua: internal error: %s [%s at %s:%d]\n", message.c_str(), condition, file, line);
  std::fflush(stderr);
  std::abort();
}

}  // namespace meihua
