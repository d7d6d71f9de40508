// The server's config file (mirage.config.v1.ServerConfig) and its defaults.
#include "server/server_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "core/common/atomic_file.h"

namespace mirage::server {
namespace {

using ::testing::HasSubstr;

TEST(ServerConfigTest, ShippedFileEqualsTheBuiltInDefaults) {
  const std::string path = std::string(MIRAGE_SOURCE_DIR) + "/config/server.textproto";
  absl::StatusOr<ServerSettings> file = LoadServerConfig(path);
  ASSERT_TRUE(file.ok()) << file.status();
  const ServerSettings d;
  EXPECT_EQ(file->address, d.address);
  EXPECT_EQ(file->models_dir, d.models_dir);
  EXPECT_EQ(file->tls.cert_file, "");
  EXPECT_EQ(file->keepalive.time_s, d.keepalive.time_s);
  EXPECT_EQ(file->keepalive.timeout_s, d.keepalive.timeout_s);
  EXPECT_EQ(file->keepalive.min_client_ping_interval_s, d.keepalive.min_client_ping_interval_s);
  EXPECT_EQ(file->keepalive.permit_without_calls, d.keepalive.permit_without_calls);
  EXPECT_EQ(file->keepalive.max_connection_age_s, d.keepalive.max_connection_age_s);
  EXPECT_EQ(file->keepalive.max_connection_age_grace_s, d.keepalive.max_connection_age_grace_s);
  EXPECT_EQ(file->limits.max_message_bytes, d.limits.max_message_bytes);
  EXPECT_EQ(file->limits.max_concurrent_streams, d.limits.max_concurrent_streams);
  EXPECT_EQ(file->limits.max_hallucinate_configurations, d.limits.max_hallucinate_configurations);
  EXPECT_EQ(file->limits.max_hallucinate_samples, d.limits.max_hallucinate_samples);
  EXPECT_EQ(file->limits.max_concurrent_hallucinate, d.limits.max_concurrent_hallucinate);
  EXPECT_EQ(file->limits.max_streams, d.limits.max_streams);
  EXPECT_EQ(file->limits.memory_quota_bytes, d.limits.memory_quota_bytes);
  EXPECT_EQ(file->limits.max_threads, d.limits.max_threads);
  EXPECT_EQ(file->metrics_address, d.metrics_address);
  EXPECT_EQ(file->log_level, d.log_level);
  EXPECT_EQ(file->log_format, d.log_format);
  EXPECT_EQ(file->reload_rpc, d.reload_rpc);
  EXPECT_EQ(file->drain_timeout_s, d.drain_timeout_s);
  EXPECT_EQ(file->planner.lfh.speed_scale, d.planner.lfh.speed_scale);
  EXPECT_EQ(file->planner.hlsd.max_speed, d.planner.hlsd.max_speed);
}

TEST(ServerConfigTest, EmptyPathGivesTheDefaults) {
  absl::StatusOr<ServerSettings> s = LoadServerConfig("");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->address, "127.0.0.1:50051");
  EXPECT_TRUE(s->Validate().ok());
}

TEST(ServerConfigTest, FieldsOverrideDefaultsIncludingThePlannerSection) {
  absl::StatusOr<ServerSettings> s = ParseServerConfig(
      R"pb(
        address: "0.0.0.0:6000"
        models_dir: "/srv/models"
        planner {
          hlsd { max_speed: 1.25 }
          lfh { speed_scale: 1.2 }
        }
        tls { cert_file: "a.crt" key_file: "a.key" client_ca_file: "ca.crt" }
        keepalive { time_s: 12 max_connection_age_s: 300 }
        limits {
          max_message_bytes: 65536
          max_hallucinate_samples: 8
          memory_quota_bytes: 268435456
          max_threads: 32
        }
        metrics { address: "127.0.0.1:9464" }
        log { level: "debug" format: FORMAT_JSON }
        admin { reload_rpc: false }
        drain_timeout_s: 2.5
      )pb",
      "test.textproto");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->address, "0.0.0.0:6000");
  EXPECT_EQ(s->models_dir, "/srv/models");
  EXPECT_EQ(s->planner.hlsd.max_speed, 1.25);
  EXPECT_EQ(s->planner.lfh.speed_scale, 1.2);
  EXPECT_TRUE(s->tls.enabled());
  EXPECT_TRUE(s->tls.mutual());
  EXPECT_EQ(s->keepalive.time_s, 12.0);
  EXPECT_EQ(s->keepalive.timeout_s, 10.0);  // untouched
  EXPECT_EQ(s->keepalive.max_connection_age_s, 300.0);
  EXPECT_EQ(s->limits.max_message_bytes, 65536);
  EXPECT_EQ(s->limits.max_hallucinate_samples, 8);
  EXPECT_EQ(s->limits.memory_quota_bytes, int64_t{256} << 20);
  EXPECT_EQ(s->limits.max_threads, 32);
  EXPECT_EQ(s->metrics_address, "127.0.0.1:9464");
  EXPECT_EQ(s->log_level, "debug");
  EXPECT_EQ(s->log_format, ServerSettings::LogFormat::kJson);
  EXPECT_FALSE(s->reload_rpc);
  EXPECT_EQ(s->drain_timeout_s, 2.5);
}

struct BadConfig {
  const char* text;
  const char* message;  // the error must contain this
};

// The expected message names the case in test names.
void PrintTo(const BadConfig& c, std::ostream* os) {
  for (const char* p = c.message; *p != 0; ++p) *os << (*p == ' ' || *p == ':' ? '_' : *p);
}

class BadServerConfigTest : public ::testing::TestWithParam<BadConfig> {};

TEST_P(BadServerConfigTest, IsRejectedNamingTheFileAndTheProblem) {
  absl::StatusOr<ServerSettings> s = ParseServerConfig(GetParam().text, "bad.textproto");
  ASSERT_FALSE(s.ok()) << GetParam().text;
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.status().message()), HasSubstr("bad.textproto"));
  EXPECT_THAT(std::string(s.status().message()), HasSubstr(GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadServerConfigTest,
    ::testing::Values(
        BadConfig{"adress: \"x:1\"", "adress"}, BadConfig{"tls { cert: \"a\" }", "cert"},
        BadConfig{"address: 5", "1:10"}, BadConfig{"address: \"nohost\"", "host:port"},
        BadConfig{"address: \"h:70000\"", "host:port"}, BadConfig{"models_dir: \"\"", "models_dir"},
        BadConfig{"tls { cert_file: \"a.crt\" }", "go together"},
        BadConfig{"tls { client_ca_file: \"ca.crt\" }", "client_ca_file"},
        BadConfig{"keepalive { time_s: 0 }", "keepalive.time_s"},
        BadConfig{"keepalive { timeout_s: -1 }", "keepalive.timeout_s"},
        BadConfig{"keepalive { max_connection_age_s: -5 }", "max_connection_age_s"},
        BadConfig{"limits { max_message_bytes: 10 }", "max_message_bytes"},
        BadConfig{"limits { max_concurrent_streams: 0 }", "max_concurrent_streams"},
        BadConfig{"limits { max_hallucinate_configurations: 0 }", "max_hallucinate_configurations"},
        BadConfig{"limits { max_hallucinate_samples: -1 }", "max_hallucinate_samples"},
        BadConfig{"limits { max_concurrent_hallucinate: 0 }", "max_concurrent_hallucinate"},
        BadConfig{"limits { max_streams: 0 }", "max_streams"},
        BadConfig{"limits { memory_quota_bytes: 0 }", "limits.memory_quota_bytes"},
        BadConfig{"limits { memory_quota_bytes: -1 }", "limits.memory_quota_bytes"},
        BadConfig{"limits { memory_quota_bytes: 2199023255552 }", "limits.memory_quota_bytes"},
        BadConfig{"limits { memory_quota_bytes: 16777216 max_message_bytes: 8388608 }",
                  "at least 4 * limits.max_message_bytes"},
        BadConfig{"limits { max_threads: 0 }", "limits.max_threads"},
        BadConfig{"limits { max_threads: -3 }", "limits.max_threads"},
        BadConfig{"limits { max_threads: 8 max_concurrent_hallucinate: 8 }",
                  "more than limits.max_concurrent_hallucinate"},
        BadConfig{"metrics { address: \"9464\" }", "metrics.address"},
        BadConfig{"log { level: \"loud\" }", "log.level"},
        BadConfig{"drain_timeout_s: nan", "drain_timeout_s"},
        BadConfig{"planner { hlsd { max_speed: -1 } }", "hlsd"},
        BadConfig{"planner { lfh { nonsense: 1 } }", "nonsense"}));

TEST(ServerConfigTest, MissingFileIsAnError) {
  absl::StatusOr<ServerSettings> s = LoadServerConfig("/nonexistent/server.textproto");
  EXPECT_FALSE(s.ok());
}

}  // namespace
}  // namespace mirage::server
