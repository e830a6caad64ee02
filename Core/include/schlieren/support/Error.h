#pragma once
// The one exception type the core throws for bad input or impossible requests.
// Messages name the offending array, index and value so the VTK and ParaView
// layers can pass them on verbatim.
#include <stdexcept>
#include <string>

namespace schlieren {

class InvalidInput : public std::invalid_argument {
public:
  explicit InvalidInput(const std::string& what) : std::invalid_argument(what) {}
};

} // namespace schlieren
