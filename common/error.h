#pragma once
// One exception type for every bad input the project rejects. Its message is
// the one line the user sees: "<file>[:line]: <what is wrong>".
#include <stdexcept>
#include <string>

namespace prism {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace prism
