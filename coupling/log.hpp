#pragma once
// Library code never prints: it reports through a Logger that app/ provides.
#include <functional>
#include <string>

namespace nmmkit {

enum class LogLevel { Debug, Info, Warn };
using Logger = std::function<void(LogLevel, const std::string&)>;

}  // namespace nmmkit
