// printf into a std::string: the tools' one helper for numbers in messages, tables and metadata
// (strf("%.4g", v), strf("0x%08x", hash)). The compiler checks the arguments against the format.
#pragma once

#include <string>

namespace sea::apps {

__attribute__((format(printf, 1, 2))) std::string strf(const char* format, ...);

}  // namespace sea::apps
