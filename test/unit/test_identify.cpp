// The identification core: maximal-length PRBS, excitations that respect
// the user's limits and refuse what does not fit, and fits of the velocity loop from a simulated
// axis (quantising encoder, measurement noise) against the true plant's frequency response:
// within 3 % up to 1000 rad/s with friction off for the paper's X and Y axes and a hidden plant of
// another order, within 10 % with friction on and the bias excitation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "identify_support.hpp"
#include "pmfbc_motion/design/balanced_truncation.hpp"
#include "pmfbc_motion/drive/excitation_player.hpp"
#include "pmfbc_motion/identify/excitation.hpp"
#include "pmfbc_motion/identify/fit.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

using test::identifyFrom;
using test::kTs;
using test::Record;
using test::run;

TEST(Prbs, MaximalLengthSequencesHaveTheirPeriodBalanceAndTwoLevelAutocorrelation) {
  for (unsigned bits = 3; bits <= 20; ++bits) {
    const std::vector<int> m = maximalLengthSequence(bits);
    ASSERT_EQ(m.size(), (std::size_t{1} << bits) - 1) << bits;
    long sum = 0;
    for (int s : m) sum += s;
    EXPECT_EQ(sum, 1) << bits << " bits: one more +1 than -1";
    if (bits > 11) continue;
    for (std::size_t lag = 1; lag < m.size(); ++lag) {
      long r = 0;
      for (std::size_t i = 0; i < m.size(); ++i) r += m[i] * m[(i + lag) % m.size()];
      ASSERT_EQ(r, -1) << bits << " bits, lag " << lag << ": not maximal length";
    }
  }
}

void expectRefused(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "not refused: expected '" << part << "'";
  } catch (const IdentifyError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Excitation, StaysWithinTheLimitsAndRefusesWhatDoesNotFit) {
  const ExcitationLimits limits{0.05, 0.3};
  const Excitation e = prbsExcitation(PrbsSpec{0.02, 0.01, 10, 2, 2, 200}, kTs, limits);
  EXPECT_EQ(e.velocity.front(), 0.02 / 201.0);
  EXPECT_EQ(e.velocity.back(), 0.0) << "ends at rest";
  EXPECT_EQ(e.period, 2046u);
  EXPECT_EQ(e.last - e.first, 2u * 2046u);
  EXPECT_LE(peakVelocity(e.velocity), limits.max_velocity);
  EXPECT_LE(peakExcursion(e.velocity, kTs), limits.max_travel);
  for (std::size_t k = e.first; k < e.last; ++k)
    ASSERT_TRUE(e.velocity[k] == 0.03 || e.velocity[k] == 0.01) << k;
  const Excitation c = chirpExcitation(ChirpSpec{0.0, 0.02, 1.0, 2000.0, 4000, 100}, kTs, limits);
  EXPECT_LE(peakVelocity(c.velocity), 0.02 + 1e-15);
  EXPECT_EQ(c.velocity.back(), 0.0);

  expectRefused(
      [&] {
        prbsExcitation(PrbsSpec{0.04, 0.02, 10, 1, 2, 200}, kTs, limits);
      },
      "exceeds max_velocity");
  expectRefused(
      [&] {
        prbsExcitation(PrbsSpec{0.02, 0.01, 14, 1, 2, 200}, kTs, limits);
      },
      "more than max_travel");
  expectRefused(
      [&] {
        prbsExcitation(PrbsSpec{0.02, 0.0, 10, 1, 2, 200}, kTs, limits);
      },
      "amplitude must be");
  expectRefused(
      [&] {
        prbsExcitation(PrbsSpec{0.02, 0.01, 25, 1, 2, 200}, kTs, limits);
      },
      "register_bits");
  expectRefused(
      [&] {
        chirpExcitation(ChirpSpec{0.0, 0.01, 1.0, 4000.0, 4000, 100}, kTs, limits);
      },
      "Nyquist");
}

TEST(Identify, FrictionOffWithinThreePercentUpTo1000RadPerSecond) {
  const MachineModel& m = test::paperConfig().machine;
  std::vector<std::pair<std::string, TransferFunction>> plants;
  for (std::size_t i = 0; i < m.axis_names.size(); ++i)
    plants.emplace_back(m.axis_names[i], m.plants[i]);
  // A hidden plant of another (second) order.
  plants.emplace_back("hidden", TransferFunction({0.0, 0.25, 0.15}, {1.0, -0.7, 0.12}, kTs));
  const Excitation e = prbsExcitation(PrbsSpec{0.0, 0.03, 12, 1, 2, 200}, kTs, {0.1, 0.3});
  std::uint32_t seed = 7;
  for (const auto& [name, plant] : plants) {
    const Record r = run(plant, e, false, 0.5e-6, seed++);
    const IdentifiedAxis id = identifyFrom(r, e);
    const double err = frequencyResponseError(id.model, plant, 1000.0);
    EXPECT_LT(err, 0.03) << name << ": order " << id.orders.na << ", validation fit "
                         << id.fit_validation << " %";
    EXPECT_GT(id.fit_validation, 80.0) << name;
    // Reduced by the design library to the designer's order (3, DC gain kept, as eq. 7-8 are
    // from eq. 5-6): the same reduced model as the true plant's.
    if (plant.den().degree() > 3) {
      const double reduced =
          frequencyResponseError(balancedTruncation(id.model, 3, true).model,
                                 balancedTruncation(plant, 3, true).model, 1000.0);
      EXPECT_LT(reduced, 0.03) << name << ": reduced to order 3";
    }
    std::printf(
        "identify %s: order %zu, fit %.2f %% (estimation) %.2f %% (validation), "
        "frequency response within %.2f %% up to 1000 rad/s\n",
        name.c_str(), id.orders.na, id.fit_estimation, id.fit_validation, err * 100);
  }
}

TEST(Identify, FrictionOnWithTheBiasExcitationWithinTenPercent) {
  const MachineModel& m = test::paperConfig().machine;
  const Excitation e = prbsExcitation(PrbsSpec{0.03, 0.02, 12, 1, 2, 200}, kTs, {0.1, 0.3});
  for (std::size_t i = 0; i < m.axis_names.size(); ++i) {
    const Record r = run(m.plants[i], e, true, 0.5e-6, 11 + static_cast<std::uint32_t>(i));
    const IdentifiedAxis id = identifyFrom(r, e);
    const double err = frequencyResponseError(id.model, m.plants[i], 1000.0);
    EXPECT_LT(err, 0.10) << m.axis_names[i] << ": order " << id.orders.na;
    std::printf("identify %s with friction: order %zu, validation fit %.2f %%, within %.2f %%\n",
                m.axis_names[i].c_str(), id.orders.na, id.fit_validation, err * 100);
  }
}

TEST(Identify, BadDataIsRefusedWithTheReason) {
  const std::vector<double> u(500, 1.0), y(400, 1.0);
  expectRefused([&] { fitArx(u, y, {}, kTs); }, "differ in length");
  std::vector<double> bad(500, 0.0);
  bad[42] = std::nan("");
  expectRefused([&] { fitArx(u, bad, {}, kTs); }, "sample 42 is not finite");
  expectRefused(
      [&] { fitArx(std::vector<double>(20, 0.0), std::vector<double>(20, 0.0), {}, kTs); },
      "too few samples");
  expectRefused([&] { fitArx(u, std::vector<double>(500, 0.0), {3, 3, 0}, kTs); }, "delay");
}

TEST(ExcitationPlayer, PlaysOneAxisOpenLoopThenIsDoneOrFaultsOutsideItsLimits) {
  const auto request = [](double travel, double ferror) {
    ExcitationRequest r;
    r.axis = 1;
    r.velocity = {0.01, 0.02, 0.02, 0.0};
    r.max_travel = travel;
    r.max_following_error = ferror;
    return r;
  };
  ExcitationPlayer p(kTs);
  std::vector<double> c{5.0, 5.0};
  EXPECT_EQ(p.step(0, 0.0, c), ExcitationPlayer::Step::kIdle);
  p.start(request(1.0, 1.0), 10);
  EXPECT_EQ(p.step(9, 0.0, c), ExcitationPlayer::Step::kIdle) << "before its start cycle";
  for (std::uint64_t k = 10; k < 14; ++k) {
    ASSERT_EQ(p.step(k, 0.1, c), ExcitationPlayer::Step::kPlaying);
    EXPECT_EQ(c[0], 0.0) << "the other axes get zero";
    EXPECT_EQ(c[1], (std::vector<double>{0.01, 0.02, 0.02, 0.0}[k - 10]));
  }
  EXPECT_EQ(p.step(14, 0.1, c), ExcitationPlayer::Step::kDone);
  EXPECT_FALSE(p.active());

  p.start(request(0.05, 1.0), 0);
  ASSERT_EQ(p.step(0, 0.0, c), ExcitationPlayer::Step::kPlaying);
  EXPECT_EQ(p.step(1, 0.06, c), ExcitationPlayer::Step::kFault);
  EXPECT_NE(std::string(p.reason()).find("beyond 0.05 m"), std::string::npos) << p.reason();
  p.start(request(1.0, 1e-3), 0);
  ASSERT_EQ(p.step(0, 0.0, c), ExcitationPlayer::Step::kPlaying);
  EXPECT_EQ(p.step(1, 0.0, c), ExcitationPlayer::Step::kPlaying) << "10 um behind the command";
  EXPECT_EQ(p.step(2, 0.01, c), ExcitationPlayer::Step::kFault) << "10 mm ahead of 30 um";
  EXPECT_NE(std::string(p.reason()).find("following error"), std::string::npos) << p.reason();
}

}  // namespace
}  // namespace pmfbc_motion
