#include <doctest/doctest.h>

#include "common/error.h"
#include "uplift/spectra_csv.h"

using namespace prism;

namespace {
std::string csv_error_of(const std::string& text) {
  try {
    parse_spectra_csv(text, "t.csv", SpectrumKind::Reflectance);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a well-formed spectra CSV parses, with comments and several columns") {
  const SpectraTable t = parse_spectra_csv(
      "# comment\nwavelength_nm,a,b\n400,0.1,0.2\n# mid comment\n500,0.3,0.4\n600, 0.5 ,1e-1\n",
      "t.csv", SpectrumKind::Reflectance);
  REQUIRE(t.names == std::vector<std::string>{"a", "b"});
  CHECK(t.wavelengths == std::vector<double>{400, 500, 600});
  CHECK(t.columns[1][2] == doctest::Approx(0.1));
  const SampledSpectrum s = t.spectrum(0);
  CHECK(s(450) == doctest::Approx(0.2));
  CHECK(s(300) == doctest::Approx(0.1));  // held below the range
  CHECK(s(800) == doctest::Approx(0.5));  // held above the range
}

TEST_CASE("each malformed CSV case gives its own error with file and line") {
  CHECK(csv_error_of("") == "t.csv: empty file (no header 'wavelength_nm,...')");
  CHECK(csv_error_of("# only comments\n\n") == "t.csv: empty file (no header 'wavelength_nm,...')");
  CHECK(csv_error_of("wavelength_nm,a\n") == "t.csv: no data rows after the header");
  CHECK(csv_error_of("lambda,a\n400,1\n") ==
        "t.csv:1: header must start with 'wavelength_nm', found 'lambda'");
  CHECK(csv_error_of("wavelength_nm,a\n400,abc\n") == "t.csv:2: column 2 (a): 'abc' is not a number");
  CHECK(csv_error_of("wavelength_nm,a\n400,0.5x\n") == "t.csv:2: column 2 (a): '0.5x' is not a number");
  CHECK(csv_error_of("wavelength_nm,a\n400,\n") == "t.csv:2: column 2 (a): '' is not a number");
  CHECK(csv_error_of("wavelength_nm,a\n400,0.1\n400,0.2\n") ==
        "t.csv:3: wavelength 400 nm does not increase (previous row: 400 nm)");
  CHECK(csv_error_of("wavelength_nm,a\n500,0.1\n400,0.2\n").find("t.csv:3: wavelength 400 nm does not increase") == 0);
  CHECK(csv_error_of("wavelength_nm,a,b\n400,0.1\n") == "t.csv:2: row has 2 cells, header has 3");
  CHECK(csv_error_of("wavelength_nm,a\n400,0.1,0.3\n") == "t.csv:2: row has 3 cells, header has 2");
  CHECK(csv_error_of("wavelength_nm,a\n400,nan\n") == "t.csv:2: column 2 (a): 'nan' is not finite");
  CHECK(csv_error_of("wavelength_nm,a\n400,inf\n") == "t.csv:2: column 2 (a): 'inf' is not finite");
  CHECK(csv_error_of("wavelength_nm,a\n400,1e999\n") == "t.csv:2: column 2 (a): '1e999' is not finite");
  CHECK(csv_error_of("wavelength_nm,a\n400,-0.02\n") ==
        "t.csv:2: column 2 (a): negative reflectance -0.02 (values down to -0.01 are clamped as measurement noise)");
  CHECK(csv_error_of("wavelength_nm,a,a\n400,1,1\n") == "t.csv:1: column name 'a' appears twice");
  CHECK(csv_error_of("wavelength_nm\n400\n") == "t.csv:1: header names no spectrum column");
  CHECK(csv_error_of(std::string("wavelength_nm,a\n400,\0\n", 22)) == "t.csv: binary data, not a CSV file");
}

TEST_CASE("missing files and directories are reported by path") {
  CHECK_THROWS_WITH_AS(read_spectra_csv("/nonexistent/x.csv", SpectrumKind::Reflectance),
                       doctest::Contains("/nonexistent/x.csv: cannot open"), Error);
  CHECK_THROWS_WITH_AS(read_spectra_csv("/tmp", SpectrumKind::Reflectance),
                       "/tmp: is a directory", Error);
}

TEST_CASE("write then read round-trips a table") {
  SpectraTable t;
  t.wavelengths = {400, 410.5, 700};
  t.names = {"x", "y y"};
  t.columns = {{0.1, 0.2, 0.3}, {0.9, 0.8, 0.123456789}};
  const std::string path = "/tmp/prism_test_roundtrip.csv";
  write_spectra_csv(path, t, "test");
  const SpectraTable r = read_spectra_csv(path, SpectrumKind::Reflectance);
  CHECK(r.names == t.names);
  CHECK(r.wavelengths == t.wavelengths);
  CHECK(r.columns[1][2] == doctest::Approx(0.123456789).epsilon(1e-9));
}

TEST_CASE("spectra plausibility (issue 29): noise below zero clamped, micrometres and percent refused with the fix") {
  // One sample at -0.001 (instrument noise): clamped to 0 with a warning.
  const SpectraTable noisy = parse_spectra_csv("wavelength_nm,a\n400,-0.001\n500,0.3\n", "t.csv", SpectrumKind::Reflectance);
  CHECK(noisy.columns[0][0] == 0.0);
  CHECK(noisy.columns[0][1] == doctest::Approx(0.3));
  REQUIRE(noisy.warnings.size() == 1);
  CHECK(noisy.warnings[0] == "t.csv: column 2 (a): 1 value between -0.001 and 0 clamped to 0 (measurement noise)");
  // Wavelengths in µm: refused, naming the fix; converted when said so.
  CHECK(csv_error_of("wavelength_nm,a\n0.4,0.2\n0.7,0.5\n") ==
        "t.csv: wavelengths 0.4..0.7 look like micrometres, prism reads nanometres: multiply them by 1000 or give --units um");
  const SpectraTable um = parse_spectra_csv("wavelength_nm,a\n0.4,0.2\n0.7,0.5\n", "t.csv", SpectrumKind::Reflectance,
                                            SpectraUnits::parse("um"));
  CHECK(um.wavelengths == std::vector<double>{400.0, 700.0});
  // Reflectance in percent: refused (L* would be ~343), converted when said so.
  CHECK(csv_error_of("wavelength_nm,a\n400,20\n700,80\n").find(
            "t.csv: column 2 (a): reflectance up to 80 looks like percent") == 0);
  const SpectraTable pc = parse_spectra_csv("wavelength_nm,a\n400,20\n700,80\n", "t.csv", SpectrumKind::Reflectance,
                                            SpectraUnits::parse("percent"));
  CHECK(pc.columns[0][1] == doctest::Approx(0.8));
  // Fluorescent samples above 1 stay accepted; above 2 with `fraction`.
  CHECK(parse_spectra_csv("wavelength_nm,a\n400,1.4\n", "t.csv", SpectrumKind::Reflectance).columns[0][0] == 1.4);
  CHECK(parse_spectra_csv("wavelength_nm,a\n400,2.5\n", "t.csv", SpectrumKind::Reflectance, SpectraUnits::parse("fraction"))
            .columns[0][0] == 2.5);
  CHECK_THROWS_WITH_AS(SpectraUnits::parse("inches"), "--units: 'inches' is not one of nm, um, fraction, percent", Error);
  // Emission: noise within 1% of the peak clamped, more refused.
  CHECK(parse_spectra_csv("wavelength_nm,a\n400,-0.5\n500,100\n", "t.csv", SpectrumKind::Emission).columns[0][0] == 0.0);
  CHECK_THROWS_AS(parse_spectra_csv("wavelength_nm,a\n400,-5\n500,100\n", "t.csv", SpectrumKind::Emission), Error);
}
