// The simulated network link: seeded, with delay, jitter, loss and (for datagrams) reordering.
#include "core/sim/link_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

namespace mirage::sim {
namespace {

std::vector<std::optional<double>> Arrivals(const LinkConfig& c, uint64_t seed, int n,
                                            double spacing = 0.05) {
  LinkModel link(c, seed);
  std::vector<std::optional<double>> out;
  for (int i = 0; i < n; ++i) out.push_back(link.Send(spacing * i));
  return out;
}

TEST(LinkModelTest, AnIdealLinkDeliversAtOnce) {
  const std::vector<std::optional<double>> a = Arrivals(LinkConfig{}, 1, 10);
  for (int i = 0; i < 10; ++i) EXPECT_DOUBLE_EQ(*a[static_cast<size_t>(i)], 0.05 * i);
  EXPECT_TRUE(LinkConfig{}.Ideal());
}

TEST(LinkModelTest, TheSameSeedGivesTheSameArrivals) {
  LinkConfig c;
  c.delay_s = 0.05;
  c.jitter_s = 0.01;
  c.loss = 0.1;
  EXPECT_EQ(Arrivals(c, 42, 500), Arrivals(c, 42, 500));
  EXPECT_NE(Arrivals(c, 42, 500), Arrivals(c, 43, 500));
}

TEST(LinkModelTest, DelayJitterAndLossHaveTheirConfiguredSizes) {
  for (Jitter j : {Jitter::kNormal, Jitter::kUniform, Jitter::kExponential}) {
    LinkConfig c;
    c.delay_s = 0.1;
    c.jitter_s = 0.02;
    c.jitter = j;
    c.loss = 0.05;
    const int n = 20000;
    const std::vector<std::optional<double>> a = Arrivals(c, 7, n);
    double sum = 0.0, squares = 0.0;
    int delivered = 0;
    for (int i = 0; i < n; ++i) {
      if (!a[static_cast<size_t>(i)]) continue;
      const double d = *a[static_cast<size_t>(i)] - 0.05 * i;
      EXPECT_GE(d, 0.0);
      sum += d;
      squares += d * d;
      ++delivered;
    }
    const double mean = sum / delivered;
    const double sd = std::sqrt(squares / delivered - mean * mean);
    EXPECT_NEAR(mean, 0.1, 0.002) << JitterName(j);
    const double expected_sd = j == Jitter::kUniform ? 0.02 / std::sqrt(3.0) : 0.02;
    EXPECT_NEAR(sd, expected_sd, 0.002) << JitterName(j);
    EXPECT_NEAR(1.0 - static_cast<double>(delivered) / n, 0.05, 0.006) << JitterName(j);
  }
}

TEST(LinkModelTest, DatagramsReorderWhenTheJitterExceedsTheirSpacing) {
  LinkConfig c;
  c.delay_s = 0.1;
  c.jitter_s = 0.05;
  const std::vector<std::optional<double>> a = Arrivals(c, 3, 1000, 0.01);
  int reordered = 0;
  for (size_t i = 1; i < a.size(); ++i) reordered += *a[i] < *a[i - 1] ? 1 : 0;
  EXPECT_GT(reordered, 100);
}

TEST(LinkModelTest, AStreamKeepsItsOrderAndTurnsLossIntoAStall) {
  LinkConfig c;
  c.delay_s = 0.1;
  c.jitter_s = 0.05;
  c.loss = 0.05;
  c.in_order = true;
  c.retransmit_s = 0.2;
  const std::vector<std::optional<double>> a = Arrivals(c, 3, 2000, 0.01);
  int stalls = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(a[i].has_value()) << "a stream loses nothing";
    if (i > 0) {
      EXPECT_GE(*a[i], *a[i - 1]);
    }
    stalls += *a[i] - 0.01 * static_cast<double>(i) >= 0.2 ? 1 : 0;
  }
  EXPECT_GT(stalls, 50);  // the retransmitted ones and those queued behind them
}

TEST(LinkModelTest, InvalidConfigsAreRefused) {
  LinkConfig c;
  EXPECT_TRUE(c.Validate().ok());
  for (double bad : {-0.1, std::nan(""), 61.0, static_cast<double>(INFINITY)}) {
    LinkConfig d;
    d.delay_s = bad;
    EXPECT_FALSE(d.Validate().ok()) << bad;
    LinkConfig j;
    j.jitter_s = bad;
    EXPECT_FALSE(j.Validate().ok()) << bad;
  }
  for (double bad : {-0.01, 1.0, std::nan("")}) {
    LinkConfig l;
    l.loss = bad;
    EXPECT_FALSE(l.Validate().ok()) << bad;
  }
  Jitter j;
  EXPECT_TRUE(ParseJitter("exponential", &j).ok());
  EXPECT_EQ(j, Jitter::kExponential);
  EXPECT_FALSE(ParseJitter("pareto", &j).ok());
}

}  // namespace
}  // namespace mirage::sim
