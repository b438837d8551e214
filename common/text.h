#pragma once
// Small text helpers shared by option parsing across folders.
#include <cctype>
#include <string>

namespace prism {

// ASCII lower case (option values are ASCII; no locale).
inline std::string ascii_lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace prism
