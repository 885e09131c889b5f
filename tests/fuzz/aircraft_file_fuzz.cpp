// libFuzzer target for the aircraft data file parser (scripts/fuzz builds and runs it under
// ASan+UBSan): any text is either refused with a ParseError at a line of it, or gives records
// that keep every rule of docs/aircraft-format.md (tests/fuzz/parser_checks.hpp).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/aircraft_file.hpp"
#include "tests/fuzz/parser_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace disnode;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const config::AircraftFile file = config::parse_aircraft_file(text, "fuzz.dat");
    fuzz::check(!file.flights.empty() || !file.specifications.empty());
    for (const config::Specification& s : file.specifications) fuzz::check_specification(s);
    for (const config::FlightRecord& f : file.flights) fuzz::check_initial(f.initial);
  } catch (const config::ParseError& error) {
    fuzz::check_error(error, "fuzz.dat", text);
  }
  return 0;
}
