#include "server/metrics/metrics_registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

namespace mirage::server::metrics {
namespace {

using ::testing::HasSubstr;

TEST(FormatValueTest, MatchesPrometheusGoClient) {
  // strconv.FormatFloat(v, 'g', -1, 64), what client_golang writes.
  EXPECT_EQ(FormatValue(0.0), "0");
  EXPECT_EQ(FormatValue(1.0), "1");
  EXPECT_EQ(FormatValue(-2.0), "-2");
  EXPECT_EQ(FormatValue(0.25), "0.25");
  EXPECT_EQ(FormatValue(0.1), "0.1");
  EXPECT_EQ(FormatValue(0.0001), "0.0001");
  EXPECT_EQ(FormatValue(0.00025), "0.00025");
  EXPECT_EQ(FormatValue(1e-5), "1e-05");
  EXPECT_EQ(FormatValue(2.5e-5), "2.5e-05");
  EXPECT_EQ(FormatValue(123456.0), "123456");
  EXPECT_EQ(FormatValue(1e6), "1e+06");
  EXPECT_EQ(FormatValue(1234567.0), "1.234567e+06");
  EXPECT_EQ(FormatValue(1.5e300), "1.5e+300");
  EXPECT_EQ(FormatValue(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatValue(std::numeric_limits<double>::infinity()), "+Inf");
  EXPECT_EQ(FormatValue(-std::numeric_limits<double>::infinity()), "-Inf");
  EXPECT_EQ(FormatValue(std::nan("")), "NaN");
}

TEST(EscapeTest, LabelValuesAndHelp) {
  EXPECT_EQ(EscapeLabelValue(R"(a\b"c)"
                             "\n"
                             "d"),
            R"(a\\b\"c\nd)");
  EXPECT_EQ(EscapeLabelValue("plain é"), "plain é");
  // HELP escapes backslash and newline only: quotes stay.
  EXPECT_EQ(EscapeHelp("say \"hi\"\\\nbye"), R"(say "hi"\\\nbye)");
}

TEST(BucketsTest, DecadeBucketsAreTheDecimalValues) {
  const std::vector<double> b = DecadeBuckets(-5, 0);
  ASSERT_EQ(b.size(), 16u);
  EXPECT_EQ(b.front(), 1e-5);
  EXPECT_EQ(b[1], 2.5e-5);
  EXPECT_EQ(b[2], 5e-5);
  EXPECT_EQ(b[9], 0.01);
  EXPECT_EQ(b[13], 0.25);
  EXPECT_EQ(b.back(), 1.0);
  const std::vector<double> e = ExponentialBuckets(1.0, 2.0, 4);
  EXPECT_EQ(e, (std::vector<double>{1, 2, 4, 8}));
}

TEST(MetricsRegistryTest, CounterAndGaugeExposition) {
  MetricsRegistry registry;
  CounterFamily& requests = registry.AddCounter(
      "test_requests_total", "Requests.\nSecond line \\ here.", {"method", "code"});
  GaugeFamily& temperature = registry.AddGauge("test_temperature", "A gauge.");
  requests.WithLabels({"Plan", "OK"}).Increment(3);
  requests.WithLabels({"Get", "NOT_FOUND"}).Increment();
  requests.WithLabels({"Plan", "OK"}).Increment();
  temperature.Get().Set(21.5);
  temperature.Get().Add(-0.25);
  EXPECT_EQ(registry.Render(),
            "# HELP test_requests_total Requests.\\nSecond line \\\\ here.\n"
            "# TYPE test_requests_total counter\n"
            "test_requests_total{method=\"Get\",code=\"NOT_FOUND\"} 1\n"
            "test_requests_total{method=\"Plan\",code=\"OK\"} 4\n"
            "# HELP test_temperature A gauge.\n"
            "# TYPE test_temperature gauge\n"
            "test_temperature 21.25\n");
}

TEST(MetricsRegistryTest, LabelValuesAreEscaped) {
  MetricsRegistry registry;
  registry.AddCounter("odd_total", "Odd labels.", {"path"})
      .WithLabels({"C:\\dir \"x\"\nnext"})
      .Increment();
  EXPECT_THAT(registry.Render(), HasSubstr("odd_total{path=\"C:\\\\dir \\\"x\\\"\\nnext\"} 1\n"));
}

TEST(MetricsRegistryTest, UnlabelledFamiliesStartAtZero) {
  MetricsRegistry registry;
  registry.AddCounter("starts_total", "Starts.");
  registry.AddCounter("labelled_total", "No series until used.", {"x"});
  EXPECT_EQ(registry.Render(),
            "# HELP starts_total Starts.\n# TYPE starts_total counter\nstarts_total 0\n"
            "# HELP labelled_total No series until used.\n# TYPE labelled_total counter\n");
}

TEST(MetricsRegistryTest, HistogramBucketsAreCumulativeWithInfSumAndCount) {
  MetricsRegistry registry;
  HistogramFamily& latency =
      registry.AddHistogram("test_latency_seconds", "Latency.", {"method"}, {0.25, 0.5, 1.0});
  Histogram& h = latency.WithLabels({"Plan"});
  for (double v : {0.125, 0.25, 0.375, 0.5, 0.75, 2.0, 3.0}) h.Observe(v);  // sum 7, exact
  EXPECT_EQ(registry.Render(),
            "# HELP test_latency_seconds Latency.\n"
            "# TYPE test_latency_seconds histogram\n"
            "test_latency_seconds_bucket{method=\"Plan\",le=\"0.25\"} 2\n"
            "test_latency_seconds_bucket{method=\"Plan\",le=\"0.5\"} 4\n"
            "test_latency_seconds_bucket{method=\"Plan\",le=\"1\"} 5\n"
            "test_latency_seconds_bucket{method=\"Plan\",le=\"+Inf\"} 7\n"
            "test_latency_seconds_sum{method=\"Plan\"} 7\n"
            "test_latency_seconds_count{method=\"Plan\"} 7\n");
  const Histogram::Snapshot s = h.Collect();
  EXPECT_EQ(s.cumulative, (std::vector<uint64_t>{2, 4, 5, 7}));
  EXPECT_EQ(s.count, 7u);
}

TEST(MetricsRegistryTest, HistogramWithoutLabelsAndSmallBounds) {
  MetricsRegistry registry;
  HistogramFamily& family = registry.AddHistogram("tiny_seconds", "Tiny.", {}, {1e-5, 2.5e-5, 1e6});
  family.Get().Observe(1e-5);  // on a bound: counted in it (le is inclusive)
  EXPECT_EQ(registry.Render(),
            "# HELP tiny_seconds Tiny.\n"
            "# TYPE tiny_seconds histogram\n"
            "tiny_seconds_bucket{le=\"1e-05\"} 1\n"
            "tiny_seconds_bucket{le=\"2.5e-05\"} 1\n"
            "tiny_seconds_bucket{le=\"1e+06\"} 1\n"
            "tiny_seconds_bucket{le=\"+Inf\"} 1\n"
            "tiny_seconds_sum 1e-05\n"
            "tiny_seconds_count 1\n");
}

TEST(MetricsRegistryTest, NanAndInfinityGoToTheInfBucket) {
  MetricsRegistry registry;
  Histogram& h = registry.AddHistogram("odd_seconds", "Odd.", {}, {1.0}).Get();
  h.Observe(std::numeric_limits<double>::infinity());
  h.Observe(std::nan(""));
  h.Observe(-1.0);  // below every bound: the first bucket
  const Histogram::Snapshot s = h.Collect();
  EXPECT_EQ(s.cumulative, (std::vector<uint64_t>{1, 3}));
  EXPECT_TRUE(std::isnan(s.sum));
  EXPECT_THAT(registry.Render(), HasSubstr("odd_seconds_sum NaN\n"));
}

TEST(MetricsRegistryTest, ReplaceAllSwapsTheWholeSet) {
  MetricsRegistry registry;
  GaugeFamily& info = registry.AddGauge("model_info", "Models.", {"policy", "version"});
  ReplaceAll(&info, {{{"a", "1"}, 1.0}, {{"b", "1"}, 1.0}});
  ReplaceAll(&info, {{{"b", "2"}, 1.0}});
  EXPECT_EQ(info.size(), 1u);
  EXPECT_EQ(registry.Render(),
            "# HELP model_info Models.\n# TYPE model_info gauge\n"
            "model_info{policy=\"b\",version=\"2\"} 1\n");
  info.Remove({"b", "2"});
  EXPECT_EQ(info.size(), 0u);
}

TEST(MetricsRegistryTest, ChildReferencesAreStableAcrossGrowth) {
  MetricsRegistry registry;
  CounterFamily& family = registry.AddCounter("many_total", "Many.", {"i"});
  Counter& first = family.WithLabels({"0"});
  for (int i = 1; i < 1000; ++i) family.WithLabels({std::to_string(i)}).Increment();
  first.Increment(7);
  EXPECT_EQ(&first, &family.WithLabels({"0"}));
  EXPECT_EQ(family.WithLabels({"0"}).Value(), 7u);
  EXPECT_EQ(family.size(), 1000u);
}

TEST(MetricsRegistryTest, ConcurrentUpdatesSumExactly) {
  MetricsRegistry registry;
  CounterFamily& counters = registry.AddCounter("hits_total", "Hits.", {"k"});
  Gauge& gauge = registry.AddGauge("level", "Level.").Get();
  Histogram& histogram = registry.AddHistogram("obs", "Obs.", {}, {0.5}).Get();
  constexpr int kThreads = 4;
  constexpr int kPerThread = 100000;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      Counter& shared = counters.WithLabels({"shared"});
      for (int i = 0; i < kPerThread; ++i) {
        shared.Increment();
        // A lookup per increment too, racing with the other threads' first lookups.
        counters.WithLabels({i % 2 == 0 ? "even" : "odd"}).Increment();
        gauge.Add(1.0);
        histogram.Observe(t % 2 == 0 ? 0.25 : 1.0);
      }
      if (t == 0) (void)registry.Render();  // a scrape while others write
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(counters.WithLabels({"shared"}).Value(), uint64_t{kThreads * kPerThread});
  EXPECT_EQ(counters.WithLabels({"even"}).Value(), uint64_t{kThreads * kPerThread / 2});
  EXPECT_EQ(counters.WithLabels({"odd"}).Value(), uint64_t{kThreads * kPerThread / 2});
  EXPECT_EQ(gauge.Value(), double{kThreads * kPerThread});
  const Histogram::Snapshot s = histogram.Collect();
  EXPECT_EQ(s.count, uint64_t{kThreads * kPerThread});
  EXPECT_EQ(s.cumulative[0], uint64_t{kThreads * kPerThread / 2});
  EXPECT_EQ(s.sum, 0.25 * (kThreads * kPerThread / 2) + 1.0 * (kThreads * kPerThread / 2));
}

TEST(MetricsRegistryDeathTest, ProgrammerErrorsAbort) {
  EXPECT_DEATH(
      {
        MetricsRegistry r;
        r.AddCounter("bad-name", "x");
      },
      "invalid metric name");
  EXPECT_DEATH(
      {
        MetricsRegistry r;
        r.AddCounter("ok_total", "x", {"__reserved"});
      },
      "invalid label name");
  EXPECT_DEATH(
      {
        MetricsRegistry r;
        r.AddHistogram("h", "x", {"le"}, {1.0});
      },
      "invalid label name");
  EXPECT_DEATH(
      {
        MetricsRegistry r;
        r.AddHistogram("h", "x", {}, {1.0});
        r.AddCounter("h_count", "x");
      },
      "clashes");
  EXPECT_DEATH(
      {
        MetricsRegistry r;
        r.AddHistogram("h", "x", {}, {1.0, 1.0});
      },
      "strictly increasing");
  EXPECT_DEATH(
      {
        MetricsRegistry r;
        r.AddCounter("c_total", "x", {"a", "b"}).WithLabels({"only one"});
      },
      "1 label values for 2 labels");
}

}  // namespace
}  // namespace mirage::server::metrics
