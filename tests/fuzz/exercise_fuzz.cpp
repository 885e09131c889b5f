// libFuzzer target for the exercise file parser (scripts/fuzz builds and runs it under
// ASan+UBSan): any text, saved as an exercise beside a copy of the shipped aircraft files, is
// either refused with a ParseError at a line of it (or of an aircraft file it names), or gives
// an exercise that keeps every rule of docs/exercise-format.md (tests/fuzz/parser_checks.hpp).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "config/exercise.hpp"
#include "tests/fuzz/parser_checks.hpp"

namespace {

namespace fs = std::filesystem;

// a folder with exercises/ (where each input goes) and aircraft/ (the shipped files)
const fs::path& work_dir() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("disnode_exercise_fuzz_" + std::to_string(getpid()));
    fs::create_directories(d / "exercises");
    fs::create_directories(d / "aircraft");
    for (const char* name : {"a4.dat", "navion.dat", "b747.dat"}) {
      fs::copy_file(fs::path(DISNODE_SOURCE_DIR) / "config" / "aircraft" / name,
                    d / "aircraft" / name, fs::copy_options::overwrite_existing);
    }
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace disnode;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const fs::path path = work_dir() / "exercises" / "fuzz.toml";
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(text.data(), static_cast<long>(text.size()));
  try {
    const config::Exercise exercise = config::load_exercise(path);
    for (const config::Specification& s : exercise.specifications) fuzz::check_specification(s);
    for (const config::AircraftSetup& a : exercise.aircraft) {
      fuzz::check_initial(a.initial);
      fuzz::check(exercise.find_specification(a.initial.type) != nullptr);
      fuzz::check(a.marking.size() <= 11);
    }
    const config::NetworkSettings& n = exercise.network;
    for (const std::uint16_t id : {n.site, n.application}) {
      fuzz::check(id >= pdu::kMinIdNumber && id <= pdu::kMaxIdNumber);
    }
    fuzz::check(n.transport.port >= 1 && n.exercise_id >= 1 &&
                (n.dis_version == 6 || n.dis_version == 7));
    const config::GeodeticOrigin& o = exercise.origin;
    fuzz::check(fuzz::finite(o.latitude_deg) && fuzz::finite(o.longitude_deg) &&
                fuzz::finite(o.altitude_m));
  } catch (const config::ParseError& error) {
    // the error is in the exercise, or in an aircraft file it names (the shipped ones parse)
    if (error.file() == path) {
      fuzz::check_error(error, path.string(), text);
    } else {
      fuzz::check(std::string(error.what()).rfind(error.file().string(), 0) == 0);
    }
  }
  return 0;
}
