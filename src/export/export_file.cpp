#include "export/export_file.h"

#include "core/io/file_io.h"

namespace meihua {

std::optional<Error> write_export_file(const std::string& path, std::string_view bytes) {
  return write_file_atomically(path, bytes);
}

}  // namespace meihua

