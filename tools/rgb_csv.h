#pragma once
// One data row "r,g,b" of the RGB CSVs that `prism query` and
// `prism mismatch` read (header r,g,b; comments '#'): both commands accept
// the same rows and give the same messages, so the row is parsed here once.
#include <array>
#include <string>

namespace prism::cli {

// Blanks around a CSV cell or line: spaces and tabs, and at the end the
// '\r' of CRLF files.
std::string trim_csv_blanks(const std::string& s);

// Three comma-separated finite numbers. `where` ("file:line") starts each
// message; throws prism::Error on more or fewer than 3 cells, a cell that is
// not a number, or one that is not finite. `cells`, when given, receives the
// three trimmed cells as written (query echoes them unchanged).
std::array<float, 3> parse_rgb_row(const std::string& line, const std::string& where,
                                   std::array<std::string, 3>* cells = nullptr);

}  // namespace prism::cli
