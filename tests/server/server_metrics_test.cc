#include "server/metrics/server_metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace mirage::server::metrics {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(ServerMetricsTest, LatencyBucketsSpanTenMicrosecondsToOneSecond) {
  const std::vector<double> b = ServerMetrics::LatencyBuckets();
  EXPECT_EQ(b.front(), 1e-5);
  EXPECT_EQ(b.back(), 1.0);
  EXPECT_EQ(b.size(), 16u);
}

TEST(ServerMetricsTest, BuildInfoAndEmptyFamiliesAtStart) {
  MetricsRegistry registry;
  ServerMetrics metrics(&registry, "0.1.0");
  const std::string text = registry.Render();
  EXPECT_THAT(text, HasSubstr("# TYPE mirage_requests_total counter\n"));
  EXPECT_THAT(text, HasSubstr("# TYPE mirage_request_duration_seconds histogram\n"));
  EXPECT_THAT(text, HasSubstr("# TYPE mirage_planner_compute_seconds histogram\n"));
  EXPECT_THAT(text, HasSubstr("# TYPE mirage_in_flight_requests gauge\n"));
  EXPECT_THAT(text, HasSubstr("\nmirage_streams_active 0\n"));
  EXPECT_THAT(text, HasSubstr("\nmirage_build_info{version=\"0.1.0\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("\nmirage_reloads_total{result=\"failure\"} 0\n"));
  EXPECT_THAT(text, HasSubstr("\nmirage_reloads_total{result=\"success\"} 0\n"));
}

TEST(ServerMetricsTest, RequestsByMethodPolicyAndCode) {
  MetricsRegistry registry;
  ServerMetrics metrics(&registry, "0.1.0");
  metrics.SetModels({{"hlsd-1.0", "hlsd", "v1"}, {"dwa", "dwa", "builtin"}});
  metrics.RecordRequest("/mirage.v1.Planner/Plan", "hlsd-1.0", 0, 0.0002);
  metrics.RecordRequest("/mirage.v1.Planner/Plan", "hlsd-1.0", 0, 0.0004);
  metrics.RecordRequest("/mirage.v1.Planner/Plan", "hlsd-1.0", 3, 0.00001);
  // Names the server does not serve share one label: clients cannot add series.
  metrics.RecordRequest("/mirage.v1.Planner/Plan", "nope", 5, 0.00001);
  metrics.RecordRequest("/mirage.v1.Planner/Plan", "nope\"2", 5, 0.00001);
  metrics.RecordRequest("/mirage.v1.Planner/ListPolicies", "", 0, 0.00003);
  const std::string text = registry.Render();
  EXPECT_THAT(text, HasSubstr("mirage_requests_total{method=\"/mirage.v1.Planner/Plan\",policy="
                              "\"hlsd-1.0\",code=\"OK\"} 2\n"));
  EXPECT_THAT(text, HasSubstr("mirage_requests_total{method=\"/mirage.v1.Planner/Plan\",policy="
                              "\"hlsd-1.0\",code=\"INVALID_ARGUMENT\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("mirage_requests_total{method=\"/mirage.v1.Planner/Plan\",policy="
                              "\"_unknown\",code=\"NOT_FOUND\"} 2\n"));
  EXPECT_THAT(text, HasSubstr("mirage_requests_total{method=\"/mirage.v1.Planner/ListPolicies\","
                              "policy=\"\",code=\"OK\"} 1\n"));
  EXPECT_THAT(text, Not(HasSubstr("nope")));
  EXPECT_THAT(text, HasSubstr("mirage_request_duration_seconds_bucket{method=\"/mirage.v1.Planner/"
                              "Plan\",policy=\"hlsd-1.0\",le=\"0.00025\"} 2\n"));
  EXPECT_THAT(text, HasSubstr("mirage_request_duration_seconds_bucket{method=\"/mirage.v1.Planner/"
                              "Plan\",policy=\"hlsd-1.0\",le=\"0.0005\"} 3\n"));
  EXPECT_THAT(text, HasSubstr("mirage_request_duration_seconds_count{method=\"/mirage.v1.Planner/"
                              "Plan\",policy=\"hlsd-1.0\"} 3\n"));
}

TEST(ServerMetricsTest, ForRequestIsStableAndCodesAreFoundOnce) {
  MetricsRegistry registry;
  ServerMetrics metrics(&registry, "0.1.0");
  ServerMetrics::RequestSeries& a = metrics.ForRequest("/m", "");
  EXPECT_EQ(&a, &metrics.ForRequest("/m", ""));
  for (int i = 0; i < 5; ++i) a.Record(i % 2 == 0 ? 0 : 99, 0.001);  // 99: UNKNOWN
  const std::string text = registry.Render();
  EXPECT_THAT(text, HasSubstr("mirage_requests_total{method=\"/m\",policy=\"\",code=\"OK\"} 3\n"));
  EXPECT_THAT(text,
              HasSubstr("mirage_requests_total{method=\"/m\",policy=\"\",code=\"UNKNOWN\"} 2\n"));
}

TEST(ServerMetricsTest, SetModelsReplacesModelInfoAndPolicyLabels) {
  MetricsRegistry registry;
  ServerMetrics metrics(&registry, "0.1.0");
  metrics.SetModels({{"a", "lfh", "1"}, {"b", "hlsd", "1"}});
  EXPECT_EQ(metrics.PolicyLabel("a"), "a");
  EXPECT_EQ(metrics.PolicyLabel(""), "");
  metrics.RecordPlannerCompute("a", 0.002);
  metrics.RecordPlannerCompute("zzz", 0.002);
  metrics.SetModels({{"b", "hlsd", "2"}});
  metrics.RecordReload(true);
  metrics.RecordReload(false);
  metrics.RecordReload(true);
  EXPECT_EQ(metrics.PolicyLabel("a"), kUnknownPolicyLabel);
  const std::string text = registry.Render();
  EXPECT_THAT(text, HasSubstr("# TYPE mirage_model_info gauge\n"
                              "mirage_model_info{policy=\"b\",kind=\"hlsd\",version=\"2\"} 1\n"
                              "# HELP"));
  EXPECT_THAT(text, Not(HasSubstr("policy=\"a\",kind")));
  EXPECT_THAT(text, HasSubstr("mirage_planner_compute_seconds_count{policy=\"a\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("mirage_planner_compute_seconds_count{policy=\"_unknown\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("mirage_reloads_total{result=\"success\"} 2\n"));
  EXPECT_THAT(text, HasSubstr("mirage_reloads_total{result=\"failure\"} 1\n"));
}

TEST(ServerMetricsTest, InFlightAndStreams) {
  MetricsRegistry registry;
  ServerMetrics metrics(&registry, "0.1.0");
  metrics.InFlight("/m").Increment();
  metrics.InFlight("/m").Increment();
  metrics.InFlight("/m").Decrement();
  metrics.streams_active().Increment();
  const std::string text = registry.Render();
  EXPECT_THAT(text, HasSubstr("mirage_in_flight_requests{method=\"/m\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("\nmirage_streams_active 1\n"));
}

}  // namespace
}  // namespace mirage::server::metrics
