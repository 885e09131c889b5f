// The seat's protocol without sockets: pages' messages in, the node flown through SeatLink and
// the messages each page is told out (docs/web.md, "Messages").

#include "node/web/seat_protocol.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace disnode::node {
namespace {

// A node of three aircraft (entities 1 and 2 piloted, 3 scripted) that records what it is told.
class RecordingNode : public SeatLink {
 public:
  struct Flown {
    std::size_t aircraft;
    PilotInput input;
  };
  std::vector<Flown> flown;
  std::vector<std::size_t> released;
  std::vector<std::pair<std::size_t, config::Weapon>> fired;
  std::vector<SeatAircraft> list = {{.id = {1, 1, 1}, .scene_id = 1, .piloted = true},
                                    {.id = {1, 1, 2}, .scene_id = 2, .piloted = true},
                                    {.id = {1, 1, 3}, .scene_id = 3, .piloted = false}};

  std::vector<SeatAircraft> aircraft() const override { return list; }
  void fly(std::size_t i, const PilotInput& input) override { flown.push_back({i, input}); }
  void release(std::size_t i) override { released.push_back(i); }
  void fire(std::size_t i, config::Weapon weapon) override { fired.emplace_back(i, weapon); }
  std::uint64_t frames() const override { return 0; }
  void snapshot(double, const SeatDetail&, SeatSnapshot&) override {}
  const dyn::TangentPlane& plane() const override { return plane_; }
  Json summary(double, HistoryRange) const override { return Json::object(); }
  std::size_t history_size() const override { return 0; }

 private:
  dyn::TangentPlane plane_{dyn::Geodetic{}};
};

constexpr std::uintptr_t kFirst = 11, kSecond = 22;

// the messages to `page`, in order
std::vector<Json> to(const std::vector<PageMessage>& messages, std::uintptr_t page) {
  std::vector<Json> out;
  for (const PageMessage& m : messages) {
    if (m.page == page) out.push_back(m.message);
  }
  return out;
}

Json pilot(int aircraft, Json flown_by) {
  return {{"type", "pilot"}, {"aircraft", aircraft}, {"flown_by", std::move(flown_by)}};
}

TEST(SeatProtocol, APageOpensInTheDefaultViewAndChangesItToOneThatCanBeDrawn) {
  RecordingNode node;
  SeatProtocol seat(node, render::View::chase);
  const std::vector<PageMessage> opened = seat.open(kFirst);
  ASSERT_EQ(opened.size(), 1u);
  EXPECT_EQ(opened[0].page, kFirst);
  EXPECT_EQ(opened[0].message, (Json{{"type", "view"}, {"view", "chase"}}));

  const SeatProtocol::Answer map = seat.take(kFirst, R"({"view": "map"})");
  EXPECT_EQ(map.outcome, SeatProtocol::Outcome::taken);
  ASSERT_EQ(map.messages.size(), 1u);
  EXPECT_EQ(map.messages[0].message["view"], "map");
  EXPECT_EQ(seat.views().at(kFirst).view, render::View::map);

  for (const char* bad :
       {R"({"view": "periscope"})", R"({"view": 3})", "[1, 2]", "not json", R"({"nothing": 1})"}) {
    EXPECT_EQ(seat.take(kFirst, bad).outcome, SeatProtocol::Outcome::bad) << bad;
  }
  EXPECT_EQ(seat.views().at(kFirst).view, render::View::map);
}

TEST(SeatProtocol, TheCockpitNeedsAPilotedAircraft) {
  RecordingNode node;
  for (SeatAircraft& a : node.list) a.piloted = false;
  SeatProtocol seat(node, render::View::map);
  seat.open(kFirst);
  EXPECT_FALSE(seat.any_piloted());
  EXPECT_EQ(seat.take(kFirst, R"({"view": "cockpit"})").outcome, SeatProtocol::Outcome::bad);
  EXPECT_EQ(seat.take(kFirst, R"({"view": "tower"})").outcome, SeatProtocol::Outcome::taken);
}

TEST(SeatProtocol, TheTowerFollowsALocalAircraftByItsSceneIdAndARemoteEntityByItsKey) {
  RecordingNode node;
  node.list[1].scene_id = 42;  // entity 1:1:2 is entity 42 of the snapshot
  SeatProtocol seat(node, render::View::tower);
  seat.open(kFirst);
  EXPECT_EQ(seat.take(kFirst, R"({"select": {"site": 1, "application": 1, "entity": 2}})").outcome,
            SeatProtocol::Outcome::taken);
  EXPECT_EQ(seat.views().at(kFirst).tower_target_id, 42u);
  seat.take(kFirst, R"({"select": {"site": 7, "application": 8, "entity": 9}})");
  EXPECT_EQ(seat.views().at(kFirst).tower_target_id, pdu::entity_key({7, 8, 9}));
  EXPECT_EQ(seat.take(kFirst, R"({"select": {"site": 7, "application": 8}})").outcome,
            SeatProtocol::Outcome::bad);
  EXPECT_EQ(
      seat.take(kFirst, R"({"select": {"site": 70000, "application": 8, "entity": 9}})").outcome,
      SeatProtocol::Outcome::bad);
  EXPECT_EQ(seat.views().at(kFirst).tower_target_id, pdu::entity_key({7, 8, 9}));
  seat.take(kFirst, R"({"select": null})");
  EXPECT_FALSE(seat.views().at(kFirst).tower_target_id);
}

TEST(SeatProtocol, AStickFliesTheAircraftItNamesWithinRange) {
  RecordingNode node;
  SeatProtocol seat(node, render::View::chase);
  seat.open(kFirst);
  const SeatProtocol::Answer a = seat.take(
      kFirst,
      R"({"stick": {"elevator": -0.5, "aileron": 0.25, "rudder": 1}, "throttle": 0.75, "aircraft": 2})");
  EXPECT_EQ(a.outcome, SeatProtocol::Outcome::flown);
  ASSERT_EQ(node.flown.size(), 1u);
  EXPECT_EQ(node.flown[0].aircraft, 1u);
  EXPECT_EQ(node.flown[0].input.elevator, -0.5);
  EXPECT_EQ(node.flown[0].input.aileron, 0.25);
  EXPECT_EQ(node.flown[0].input.rudder, 1.0);
  EXPECT_EQ(node.flown[0].input.throttle, 0.75);
  EXPECT_TRUE(seat.flown(1));
  EXPECT_FALSE(seat.flown(0));

  // out of range, not a number, a scripted aircraft, no aircraft named with two piloted ones
  for (const char* bad :
       {R"({"stick": {"elevator": 1.5, "aileron": 0, "rudder": 0}, "aircraft": 2})",
        R"({"stick": {"elevator": 0, "aileron": 0, "rudder": 0}, "throttle": -0.1, "aircraft": 2})",
        R"({"stick": {"elevator": "up", "aileron": 0, "rudder": 0}, "aircraft": 2})",
        R"({"stick": {"elevator": 0, "aileron": 0}, "aircraft": 2})",
        R"({"stick": {"elevator": 0, "aileron": 0, "rudder": 0}, "aircraft": 3})",
        R"({"stick": {"elevator": 0, "aileron": 0, "rudder": 0}})"}) {
    EXPECT_EQ(seat.take(kFirst, bad).outcome, SeatProtocol::Outcome::bad) << bad;
  }
  EXPECT_EQ(node.flown.size(), 1u);
}

TEST(SeatProtocol, WithOnePilotedAircraftAStickNeedNotNameIt) {
  RecordingNode node;
  node.list[1].piloted = false;
  SeatProtocol seat(node, render::View::chase);
  seat.open(kFirst);
  EXPECT_EQ(seat.take(kFirst, R"({"stick": {"elevator": 0.1, "aileron": 0, "rudder": 0}})").outcome,
            SeatProtocol::Outcome::flown);
  ASSERT_EQ(node.flown.size(), 1u);
  EXPECT_EQ(node.flown[0].aircraft, 0u);
  EXPECT_FALSE(node.flown[0].input.throttle);  // kept as it is
}

TEST(SeatProtocol, OnePilotAtATimeTheOthersToldAndTheAircraftFreedWhenItsPageCloses) {
  RecordingNode node;
  SeatProtocol seat(node, render::View::chase);
  seat.open(kFirst);
  seat.open(kSecond);
  const std::string stick =
      R"({"stick": {"elevator": 0, "aileron": 0, "rudder": 0}, "aircraft": 1})";

  // the first page takes aircraft 1: each page is told, once
  const SeatProtocol::Answer took = seat.take(kFirst, stick);
  EXPECT_EQ(took.outcome, SeatProtocol::Outcome::flown);
  EXPECT_EQ(to(took.messages, kFirst), std::vector<Json>{pilot(1, "you")});
  EXPECT_EQ(to(took.messages, kSecond), std::vector<Json>{pilot(1, "another page")});
  EXPECT_TRUE(seat.take(kFirst, stick).messages.empty());  // told already

  // the second page's stick is refused and flies nothing
  EXPECT_EQ(seat.take(kSecond, stick).outcome, SeatProtocol::Outcome::refused);
  EXPECT_EQ(node.flown.size(), 2u);

  // a page opening now hears who flies it
  constexpr std::uintptr_t kThird = 33;
  EXPECT_EQ(to(seat.open(kThird), kThird).back(), pilot(1, "another page"));

  // the first page closes: the aircraft goes back to its schedule, the others are told
  const std::vector<PageMessage> closed = seat.close(kFirst);
  EXPECT_EQ(node.released, std::vector<std::size_t>{0});
  EXPECT_EQ(to(closed, kSecond), std::vector<Json>{pilot(1, nullptr)});
  EXPECT_EQ(to(closed, kThird), std::vector<Json>{pilot(1, nullptr)});
  EXPECT_TRUE(to(closed, kFirst).empty());
  EXPECT_FALSE(seat.views().contains(kFirst));

  // now the second page may fly it
  EXPECT_EQ(seat.take(kSecond, stick).outcome, SeatProtocol::Outcome::flown);
  EXPECT_TRUE(seat.close(kThird).empty());  // it flew nothing
  EXPECT_EQ(node.released.size(), 1u);
}

TEST(SeatProtocol, OnlyThePageThatFliesTheAircraftFiresIt) {
  RecordingNode node;
  SeatProtocol seat(node, render::View::chase);
  seat.open(kFirst);
  seat.open(kSecond);
  const std::string gun = R"({"fire": "gun", "aircraft": 1})";

  // nobody flies aircraft 1 yet: no page may fire it
  EXPECT_EQ(seat.take(kFirst, gun).outcome, SeatProtocol::Outcome::refused);
  EXPECT_TRUE(node.fired.empty());

  // the first page takes it with its stick, then fires its gun and a missile
  seat.take(kFirst, R"({"stick": {"elevator": 0, "aileron": 0, "rudder": 0}, "aircraft": 1})");
  const SeatProtocol::Answer fired = seat.take(kFirst, gun);
  EXPECT_EQ(fired.outcome, SeatProtocol::Outcome::fired);
  EXPECT_TRUE(fired.messages.empty());
  EXPECT_EQ(seat.take(kFirst, R"({"fire": "missile", "aircraft": 1})").outcome,
            SeatProtocol::Outcome::fired);
  const std::vector<std::pair<std::size_t, config::Weapon>> shots = {{0, config::Weapon::gun},
                                                                     {0, config::Weapon::missile}};
  EXPECT_EQ(node.fired, shots);

  // the second page is refused; the first may not fire aircraft 2, which nobody flies
  EXPECT_EQ(seat.take(kSecond, gun).outcome, SeatProtocol::Outcome::refused);
  EXPECT_EQ(seat.take(kFirst, R"({"fire": "gun", "aircraft": 2})").outcome,
            SeatProtocol::Outcome::refused);

  // no such weapon, not a word, a scripted or unknown aircraft, an entity number as text, no
  // aircraft named with two piloted ones
  for (const char* bad : {R"({"fire": "laser", "aircraft": 1})", R"({"fire": 1, "aircraft": 1})",
                          R"({"fire": null, "aircraft": 1})", R"({"fire": "gun", "aircraft": 3})",
                          R"({"fire": "gun", "aircraft": 9})",
                          R"({"fire": "gun", "aircraft": "1"})", R"({"fire": "gun"})"}) {
    EXPECT_EQ(seat.take(kFirst, bad).outcome, SeatProtocol::Outcome::bad) << bad;
  }
  EXPECT_EQ(node.fired, shots);

  // with the first page gone, the second fires once it flies the aircraft
  seat.close(kFirst);
  EXPECT_EQ(seat.take(kSecond, gun).outcome, SeatProtocol::Outcome::refused);
  seat.take(kSecond, R"({"stick": {"elevator": 0, "aileron": 0, "rudder": 0}, "aircraft": 1})");
  EXPECT_EQ(seat.take(kSecond, gun).outcome, SeatProtocol::Outcome::fired);
  EXPECT_EQ(node.fired.size(), 3u);
}

TEST(SeatProtocol, WithOnePilotedAircraftAShotNeedNotNameIt) {
  RecordingNode node;
  node.list[0].piloted = false;
  SeatProtocol seat(node, render::View::chase);
  seat.open(kFirst);
  seat.take(kFirst, R"({"stick": {"elevator": 0, "aileron": 0, "rudder": 0}})");
  EXPECT_EQ(seat.take(kFirst, R"({"fire": "missile"})").outcome, SeatProtocol::Outcome::fired);
  ASSERT_EQ(node.fired.size(), 1u);
  EXPECT_EQ(node.fired[0].first, 1u);
  EXPECT_EQ(node.fired[0].second, config::Weapon::missile);
}

}  // namespace
}  // namespace disnode::node
