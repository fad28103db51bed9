// Maps a person drew: text and PNG round trips, and every kind of bad file as a clear error.
#include <catch2/catch.hpp>
#include <fstream>

#include "sim_test_util.h"
#include "svc/sim/error.h"
#include "svc/sim/map.h"

using namespace svc::sim;
using namespace svc::sim::test;

namespace {

const std::string kText =
    "##########\n"
    "#R..dd...#\n"
    "#.##..B..#\n"
    "#..d.....#\n"
    "#.....##.#\n"
    "#..B...d.#\n"
    "#........#\n"
    "##########\n";

// The MapError's message for `bytes`, or "" when it parses.
std::string map_error(const std::string& bytes) {
  try {
    parse_map(bytes);
  } catch (const MapError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a text map is read as drawn", "[map][file]") {
  const Map map = parse_map(kText);
  CHECK(map.height == 8);
  CHECK(map.width == 10);
  REQUIRE(map.start.has_value());
  CHECK(*map.start == Position{1, 1});
  CHECK(map.at(1, 1) == Cell::kClean);
  CHECK(map.at(1, 4) == Cell::kDirt);
  CHECK(map.at(2, 2) == Cell::kWall);
  CHECK(map.at(2, 6) == Cell::kHeavyDirt);
  CHECK(map.count(Cell::kDirt) == 4);
  CHECK(encode_map_text(map) == kText);
  CHECK(parse_map("##########\r\n" + kText.substr(11)).cells == map.cells);  // CRLF too
}

TEST_CASE("text and PNG maps round-trip", "[map][file]") {
  Config config;
  config.height = 30;
  config.width = 41;
  for (Generator g : {Generator::kPaper, Generator::kRooms}) {
    config.generator = g;
    Random rng(9);
    Map map = generate_map(config, rng);
    map.start = Position{3, 4};
    map.at(3, 4) = Cell::kClean;
    const Map from_text = parse_map(encode_map_text(map));
    CHECK(from_text.cells == map.cells);
    CHECK(from_text.start == map.start);
    const std::string png = encode_map_png(map);
    CHECK(png.substr(0, 4) == "\x89PNG");
    const Map from_png = parse_map(png);
    CHECK(from_png.cells == map.cells);
    CHECK(from_png.start == map.start);
  }
}

TEST_CASE("a map file plays as drawn, from a path", "[map][file]") {
  const std::string path = std::string(SVC_TEST_TMPDIR) + "/drawn_map.png";
  {
    std::ofstream out(path, std::ios::binary);
    out << encode_map_png(parse_map(kText));
  }
  Config config;
  config.generator = Generator::kFile;
  config.map_path = path;
  Env env(config);
  env.reset();
  CHECK(env.world().robot() == Position{1, 1});
  CHECK(env.config().height == 8);
  CHECK(env.config().width == 10);
  CHECK(env.stats().initial_dirt == 4);
}

TEST_CASE("bad map files are clear errors", "[map][file]") {
  CHECK_THAT(map_error(""), Catch::Contains("empty"));
  CHECK_THAT(map_error("########\n#......#\n#.....#\n"), Catch::Contains("line 3"));
  CHECK_THAT(map_error(kText.substr(0, 11) + "#R..xd...#\n" + kText.substr(22)),
             Catch::Contains("unknown character 'x' at line 2, column 5"));
  CHECK_THAT(map_error(kText.substr(0, 11) + "#R..dR...#\n" + kText.substr(22)),
             Catch::Contains("second start"));
  // Positions count from 1 in every message, as the lines and columns of a text map do.
  CHECK_THAT(map_error("#.########\n" + kText.substr(11)),
             Catch::Contains("border must be wall, but row 1, column 2 is"));
  CHECK_THAT(map_error(kText.substr(0, 11) + "#R..\x1b" + "d...#\n" + kText.substr(22)),
             Catch::Contains("unknown character '\\x1B' at line 2, column 5"));
  CHECK_THAT(map_error(kText.substr(0, 11) + "#R..\xc3" + "d...#\n" + kText.substr(22)),
             Catch::Contains("'\\xC3'"));
  CHECK_THAT(map_error("#####\n#R..#\n#####\n"), Catch::Contains("8..1024"));
  std::string all_wall;
  for (int i = 0; i < 8; ++i) all_wall += "########\n";
  CHECK_THAT(map_error(all_wall), Catch::Contains("no cell"));

  const std::string png = encode_map_png(parse_map(kText));
  CHECK_THAT(map_error(png.substr(0, png.size() / 2)), Catch::Contains("PNG"));
  std::string corrupt = png;
  for (std::size_t i = 16; i < corrupt.size(); i += 3) corrupt[i] = char(corrupt[i] ^ 0x5a);
  CHECK_THAT(map_error(corrupt), Catch::Contains("PNG"));
  CHECK_THAT(map_error(png.substr(0, 8)), Catch::Contains("PNG"));
  // A few bytes claiming 30000 x 30000 pixels are refused before anything is decoded.
  std::string huge = png.substr(0, 33);
  huge.replace(16, 8, std::string("\x00\x00\x75\x30\x00\x00\x75\x30", 8));
  CHECK_THAT(map_error(huge), Catch::Contains("30000 x 30000"));

  CHECK_THROWS_WITH(load_map_file("/nonexistent/map.png"), Catch::Contains("cannot open"));
}

TEST_CASE("a bad map given to an environment is a clear error", "[map][file]") {
  CHECK_THROWS_AS(Env(text_map_config("not a map")), MapError);
}
