// End-to-end: TLS and mutual TLS on a real mirage-server process, with certificates made by
// openssl for the test (a CA, a server certificate for 127.0.0.1, a client certificate, and a
// client certificate from a CA the server does not trust), through the client library.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "client/service/planner_client.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace mirage {
namespace {

// Runs 'command' through the shell; true on exit 0.
bool Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

class TlsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScopedTestDir();
    const std::string d = dir_->path();
    const std::string key = "-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
    const std::string quiet = " >/dev/null 2>&1";
    std::ofstream(d + "/server.ext") << "subjectAltName=IP:127.0.0.1,DNS:localhost\n"
                                     << "extendedKeyUsage=serverAuth\n";
    std::ofstream(d + "/client.ext") << "extendedKeyUsage=clientAuth\n";
    ok_ = true;
    for (const std::string ca : {"ca", "rogue-ca"}) {
      ok_ = ok_ && Shell("cd " + d + " && openssl req -x509 " + key + " -keyout " + ca +
                         ".key -out " + ca + ".crt -days 2 -subj /CN=" + ca + quiet);
    }
    auto sign = [&](const std::string& name, const std::string& ca, const std::string& ext) {
      return Shell("cd " + d + " && openssl req " + key + " -keyout " + name + ".key -out " + name +
                   ".csr -subj /CN=" + name + quiet + " && openssl x509 -req -in " + name +
                   ".csr -CA " + ca + ".crt -CAkey " + ca + ".key -CAcreateserial -days 2 -out " +
                   name + ".crt -extfile " + ext + quiet);
    };
    ok_ = ok_ && sign("server", "ca", "server.ext") && sign("robot", "ca", "client.ext") &&
          sign("intruder", "rogue-ca", "client.ext");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  static std::string File(const std::string& name) { return dir_->path() + "/" + name; }

  // Starts a server with TLS (mutual when 'mutual').
  void StartServer(bool mutual) {
    ASSERT_TRUE(ok_) << "openssl could not make the test certificates";
    const std::string config = File(mutual ? "mtls.textproto" : "tls.textproto");
    std::ofstream(config) << "tls { cert_file: '" << File("server.crt") << "' key_file: '"
                          << File("server.key") << "'"
                          << (mutual ? " client_ca_file: '" + File("ca.crt") + "'" : "") << " }\n";
    std::string line;
    ASSERT_TRUE(server_.Start(
        MIRAGE_SERVER_BINARY,
        {"--config", config, "--models", std::string(MIRAGE_SOURCE_DIR) + "/models"}, &line))
        << line;
  }

  // ListPolicies through the client library with 'options' (its target set here).
  absl::Status Call(client::ChannelOptions options) {
    options.target = server_.target();
    absl::StatusOr<client::PlannerClient> c = client::PlannerClient::Connect(options);
    if (!c.ok()) return c.status();
    absl::StatusOr<v1::ListPoliciesResponse> r = c->ListPolicies(5.0);
    if (!r.ok()) return r.status();
    return r->policies_size() > 0 ? absl::OkStatus() : absl::InternalError("no policies");
  }

  static client::ChannelOptions Trusting(const std::string& cert = "") {
    client::ChannelOptions o;
    o.ca_file = File("ca.crt");
    if (!cert.empty()) {
      o.cert_file = File(cert + ".crt");
      o.key_file = File(cert + ".key");
    }
    return o;
  }

  static testing::ScopedTestDir* dir_;
  static bool ok_;
  testing::ServerProcess server_;
};

testing::ScopedTestDir* TlsTest::dir_ = nullptr;
bool TlsTest::ok_ = false;

TEST_F(TlsTest, TlsServerAnswersClientsThatTrustItsCaOnly) {
  StartServer(false);
  EXPECT_TRUE(Call(Trusting()).ok());
  EXPECT_TRUE(Call(Trusting("robot")).ok());  // a certificate it did not ask for is fine
  EXPECT_EQ(Call(client::ChannelOptions{}).code(), absl::StatusCode::kUnavailable);  // plaintext
  client::ChannelOptions wrong_ca;
  wrong_ca.ca_file = File("rogue-ca.crt");
  EXPECT_EQ(Call(wrong_ca).code(), absl::StatusCode::kUnavailable);
  client::ChannelOptions wrong_name = Trusting();
  wrong_name.server_name = "planner.example.com";  // not in the certificate
  EXPECT_EQ(Call(wrong_name).code(), absl::StatusCode::kUnavailable);
}

TEST_F(TlsTest, MutualTlsRefusesClientsWithoutATrustedCertificate) {
  StartServer(true);
  EXPECT_TRUE(Call(Trusting("robot")).ok());
  EXPECT_EQ(Call(Trusting()).code(), absl::StatusCode::kUnavailable);            // no cert
  EXPECT_EQ(Call(Trusting("intruder")).code(), absl::StatusCode::kUnavailable);  // rogue CA
  EXPECT_EQ(Call(client::ChannelOptions{}).code(), absl::StatusCode::kUnavailable);
}

TEST_F(TlsTest, ClientRefusesACertificateWithoutItsKey) {
  client::ChannelOptions o = Trusting();
  o.cert_file = File("robot.crt");
  EXPECT_EQ(client::MakeChannel(o).status().code(), absl::StatusCode::kInvalidArgument);
  o.key_file = File("server.ext");  // not PEM
  EXPECT_EQ(client::MakeChannel(o).status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST_F(TlsTest, ServerWithAnUnreadableCertificateDoesNotStart) {
  ASSERT_TRUE(ok_);
  const std::string config = File("broken.textproto");
  std::ofstream(config) << "tls { cert_file: '" << File("missing.crt") << "' key_file: '"
                        << File("server.key") << "' }\n";
  std::string line;
  EXPECT_FALSE(server_.Start(
      MIRAGE_SERVER_BINARY,
      {"--config", config, "--models", std::string(MIRAGE_SOURCE_DIR) + "/models"}, &line));
}

}  // namespace
}  // namespace mirage
