// meihua core: data files shipped in data/ and embedded in the binary at build time.
#pragma once

#include <string_view>

namespace meihua {

// Contents of data/<name> (e.g. "stance_graph.json"), or an empty view if none.
std::string_view embedded_file(std::string_view name);

}  // namespace meihua
