#include "controller_input.hpp"

#if __has_include("sea/io/controller_json.hpp")
#include "sea/io/controller_json.hpp"
#define SEA_RUN_HAVE_CONTROLLER_JSON 0
#endif

namespace sea::run {

std::expected<LoadedController, std::string> load_controller(const std::string& path) {
  return std::unexpected(path + ": this build has no controller.json reader yet (io/controller_json.hpp)");
}

}  // namespace sea::run
