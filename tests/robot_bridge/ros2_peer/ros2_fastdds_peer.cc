// ros2_fastdds_peer: the robot's side of the ROS 2 bridge tests on the other DDS implementation.
// The bridge and mirage-ros2-sim speak ROS 2's wire on Cyclone DDS; this peer speaks it on Fast
// DDS (the default RMW of Humble and Jazzy), with types fastddsgen generated from the same IDL,
// so what the tests check is that the bridge talks to a ROS 2 robot it did not build itself
// (docs/design/ros2_backend.md). It steps the built-in 2-D simulator on a BARN world in real
// time (RealtimeSimLoop, as mirage-ros2-sim does) and plays the robot's drivers and the operator:
// - publishes sensor_msgs/LaserScan on scan (frame "laser", sensor-data QoS: best effort;
//   --scan-reliable) and nav_msgs/Odometry on odom ("odom" -> "base_link", reliable) every
//   period; takes geometry_msgs/Twist (or TwistStamped) on cmd_vel into the simulation;
// - sends the goals (--goal X,Y..., else the world's) one by one on goal_pose (PoseStamped,
//   reliable, volatile or --latched-goal) once the bridge's goal reader has matched, each sent
//   once, the next when goal_reached (reliable, transient local) reports the one last sent;
// - checks every cmd_vel (finite, |linear.x| <= 2, |angular.z| <= 4, nothing else set) and every
//   goal_reached (the goal last sent);
// - times the bridge's stops: --measure-stop, a zero cmd_vel within --stop-within-ms of SIGUSR1;
//   --drop-scans-after S, the scans stop S s into the run and a zero cmd_vel must follow within
//   --stop-within-ms + --scan-timeout-ms of the last scan. Either ends the run when decided.
//
// Loopback only: it refuses to start without $FASTRTPS_DEFAULT_PROFILES_FILE (the tests'
// tests/robot_bridge/ros2/fastdds_loopback.xml) unless --allow-default-transport. Topics are in
// --namespace; the domain is --domain, else $ROS_DOMAIN_ID, else 0.
// Exit status: 5 a check failed or a timed stop was late (or never came), else the run's: 0
// reached the goal (or the timed stop was in time), 2 collided, 3 timed out, 4 stopped before
// the end (SIGINT, SIGTERM); 1 an error (bad flags or world, DDS could not start, no goal
// reader within 10 s).
// The Fast DDS endpoints are fastdds_peer.h, the checks peer_checks.h; this file wires them to
// the loop and parses the flags.

#include <pthread.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "robot_bridge/realtime_sim_flags.h"
#include "robot_bridge/realtime_sim_loop.h"
#include "tests/robot_bridge/ros2_peer/fastdds_peer.h"
#include "tests/robot_bridge/ros2_peer/peer_checks.h"

namespace {

namespace robot_bridge = mirage::robot_bridge;
namespace peer = mirage::robot_bridge::ros2_peer;
using Clock = std::chrono::steady_clock;

constexpr char kProgram[] = "ros2_fastdds_peer";
constexpr std::chrono::seconds kGoalReaderWait{10};

struct Options {
  robot_bridge::RealtimeSimOptions sim;
  std::string ns = "/";
  int domain_id = -1;  // -1: $ROS_DOMAIN_ID, else 0
  bool scan_reliable = false;
  bool latched_goal = false;
  bool cmd_vel_stamped = false;
  std::vector<std::string> goals;
  peer::CheckOptions checks;
  bool allow_default_transport = false;
};

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "%s: %s\n", kProgram, std::string(status.message()).c_str());
  return 1;
}

void AddFlags(CLI::App* app, Options* o) {
  robot_bridge::AddRealtimeSimFlags(app, &o->sim);
  app->add_option("--namespace", o->ns, "ROS 2 namespace of the topics")->capture_default_str();
  app->add_option("--domain", o->domain_id, "DDS domain (default: $ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  app->add_flag("--scan-reliable", o->scan_reliable,
                "publish scans reliable instead of best effort (sensor data)");
  app->add_flag("--latched-goal", o->latched_goal,
                "publish goals transient local, depth 1 (else volatile, as RViz2)");
  app->add_flag("--cmd-vel-stamped", o->cmd_vel_stamped,
                "take cmd_vel as geometry_msgs/TwistStamped");
  app->add_option("--goal", o->goals,
                  "a goal X,Y in the odometry frame, repeatable, sent in order "
                  "(default: the world's goal; --goal=-1,2 for a negative X)");
  CLI::Option* drop =
      app->add_option("--drop-scans-after", o->checks.drop_scans_after_s,
                      "stop publishing scans this many seconds after the first cmd_vel; a "
                      "zero cmd_vel must follow")
          ->check(CLI::NonNegativeNumber);
  app->add_option("--stop-within-ms", o->checks.stop_within_ms,
                  "a stop's zero cmd_vel must come this soon")
      ->check(CLI::Range(0, 60000))
      ->capture_default_str();
  app->add_option("--scan-timeout-ms", o->checks.scan_timeout_ms,
                  "the bridge's scan timeout, added to --stop-within-ms for a scan dropout")
      ->check(CLI::Range(0, 60000))
      ->capture_default_str();
  app->add_flag("--measure-stop", o->checks.measure_stop,
                "on SIGUSR1, time the first zero cmd_vel after it (ends the run)")
      ->excludes(drop);
  app->add_flag("--allow-default-transport", o->allow_default_transport,
                "run without $FASTRTPS_DEFAULT_PROFILES_FILE (Fast DDS's defaults: every "
                "interface, multicast)");
}

// Traffic in the tests stays on loopback: the profile must be named and readable, or Fast DDS
// falls back to its defaults without a word.
absl::Status CheckProfile(bool allow_default_transport) {
  const char* file = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  if (file == nullptr || *file == '\0') {
    if (allow_default_transport) return absl::OkStatus();
    return absl::FailedPreconditionError(
        "FASTRTPS_DEFAULT_PROFILES_FILE is not set: set it to a loopback profile "
        "(tests/robot_bridge/ros2/fastdds_loopback.xml), or pass --allow-default-transport");
  }
  if (!std::ifstream(file).good()) {
    return absl::FailedPreconditionError(
        absl::StrCat("FASTRTPS_DEFAULT_PROFILES_FILE: cannot read ", file));
  }
  return absl::OkStatus();
}

// SIGINT, SIGTERM and SIGUSR1 are blocked in every thread (Fast DDS's too: they start after
// this) and taken here, so SIGUSR1's time is read when it comes, not in a handler.
class SignalThread {
 public:
  SignalThread(peer::PeerChecks* checks, bool measure_stop) {
    sigemptyset(&set_);
    for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    thread_ = std::thread([this, checks, measure_stop] { Wait(checks, measure_stop); });
  }
  ~SignalThread() {
    quit_ = true;
    thread_.join();
  }
  bool stopped() const { return stopped_.load(); }

 private:
  void Wait(peer::PeerChecks* checks, bool measure_stop) {
    const timespec poll{0, 100 * 1000 * 1000};  // sees quit_ within 100 ms
    while (!quit_) {
      const int s = sigtimedwait(&set_, nullptr, &poll);
      if (s == SIGUSR1 && measure_stop) {
        checks->OnStopSignal(Clock::now());
      } else if (s == SIGUSR1) {
        std::printf("%s: SIGUSR1 ignored (no --measure-stop)\n", kProgram);
        std::fflush(stdout);
      } else if (s == SIGINT || s == SIGTERM) {
        stopped_ = true;
      }
    }
  }

  sigset_t set_;
  std::atomic<bool> quit_{false}, stopped_{false};
  std::thread thread_;
};

absl::StatusOr<std::vector<peer::Goal>> Goals(const Options& o,
                                              const robot_bridge::RealtimeSimLoop& loop) {
  std::vector<peer::Goal> goals;
  for (const std::string& text : o.goals) {
    absl::StatusOr<peer::Goal> g = peer::ParseGoal(text);
    if (!g.ok()) return g.status();
    goals.push_back(*g);
  }
  if (goals.empty()) goals.push_back({loop.world().goal.x, loop.world().goal.y});
  return goals;
}

// The DDS domain: --domain, else $ROS_DOMAIN_ID, else 0 (ROS 2's rule, written out here rather
// than shared with the bridge, so the test does not take the bridge's naming on trust).
absl::StatusOr<uint32_t> Domain(int configured) {
  if (configured >= 0) return static_cast<uint32_t>(configured);
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0u;
  char* end = nullptr;
  const long d = std::strtol(env, &end, 10);
  if (*end != '\0' || d < 0 || d > 232) {
    return absl::InvalidArgumentError(absl::StrCat("ROS_DOMAIN_ID '", env, "' is not 0-232"));
  }
  return static_cast<uint32_t>(d);
}

// ROS 2's DDS topic of 'name' in namespace 'ns' ("/" or "/a/b"): "rt" + the full name.
absl::StatusOr<std::string> Topic(const std::string& ns, const char* name) {
  if (ns.empty() || ns.front() != '/' || (ns.size() > 1 && ns.back() == '/') ||
      ns.find("//") != std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat("--namespace '", ns, "' is not /, /a or /a/b"));
  }
  return absl::StrCat("rt", ns == "/" ? "" : ns, "/", name);
}

absl::StatusOr<peer::FastDdsPeerOptions> PeerOptions(const Options& o) {
  absl::StatusOr<uint32_t> domain = Domain(o.domain_id);
  if (!domain.ok()) return domain.status();
  peer::FastDdsPeerOptions p;
  p.domain = *domain;
  p.scan_reliable = o.scan_reliable;
  p.latched_goal = o.latched_goal;
  p.cmd_vel_stamped = o.cmd_vel_stamped;
  p.allow_default_transport = o.allow_default_transport;
  for (const auto& [name, out] : {std::pair<const char*, std::string*>{"scan", &p.scan},
                                  {"odom", &p.odom},
                                  {"goal_pose", &p.goal},
                                  {"cmd_vel", &p.cmd_vel},
                                  {"goal_reached", &p.goal_reached}}) {
    absl::StatusOr<std::string> n = Topic(o.ns, name);
    if (!n.ok()) return n.status();
    *out = *n;
  }
  return p;
}

// The run: wait for the bridge's goal reader, send the first goal, then the loop until the world
// ends, a timed check is decided or a signal. Returns the exit status.
int Run(robot_bridge::RealtimeSimLoop* loop, peer::PeerChecks* checks,
        const peer::FastDdsPeerOptions& p, const SignalThread& signals) {
  // Set once created; the goal_reached callback (a Fast DDS thread) sends the next goal with it.
  std::atomic<peer::FastDdsPeer*> dds_for_goals{nullptr};
  absl::StatusOr<std::unique_ptr<peer::FastDdsPeer>> created = peer::FastDdsPeer::Create(
      p,
      [loop, checks](const peer::CmdVel& c) {
        checks->OnCommand(c.linear, c.angular, Clock::now());
        loop->OnCommand({c.linear[0], c.angular[2]});
      },
      [checks, &dds_for_goals](double x, double y, bool ours) {
        peer::FastDdsPeer* d = dds_for_goals.load();
        if (std::optional<peer::Goal> next = checks->OnGoalReached(x, y, ours);
            next && d != nullptr) {
          d->PublishGoal(next->x, next->y);
        }
      });
  if (!created.ok()) return Fail(created.status());
  peer::FastDdsPeer* dds = created->get();
  dds_for_goals = dds;
  std::printf("%s: world %d, domain %u, publishing %s %s %s, listening on %s %s\n", kProgram,
              loop->world().index, p.domain, p.scan.c_str(), p.odom.c_str(), p.goal.c_str(),
              p.cmd_vel.c_str(), p.goal_reached.c_str());
  std::fflush(stdout);
  const auto keep_going = [&signals] { return !signals.stopped(); };
  absl::Status matched = dds->WaitForGoalReader(kGoalReaderWait, keep_going);
  if (!matched.ok() && !absl::IsCancelled(matched)) return Fail(matched);
  if (matched.ok()) {
    const peer::Goal first = checks->FirstGoal();
    dds->PublishGoal(first.x, first.y);
    const double period = loop->config().control_period;
    loop->Run([&] { return keep_going() && checks->KeepGoing(Clock::now()); },
              /*poll=*/{},  // the commands arrive through a listener
              [&](const mirage::sim::Observation& obs) {
                if (checks->ShouldPublishScan(Clock::now())) {
                  dds->PublishScan(loop->config().lidar, obs.ranges, period);
                }
                dds->PublishOdometry(obs);
              });
  }
  checks->Finish(signals.stopped());
  if (absl::Status s = loop->Report(kProgram); !s.ok()) return Fail(s);
  std::printf("%s: %s\n", kProgram, checks->Summary().c_str());
  std::fflush(stdout);
  created->reset();  // leave the domain before the exit status
  if (checks->check_failures() > 0) return 5;
  if (std::optional<int> timed = checks->timed_result()) return *timed;
  return loop->exit_code();
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{
      "The robot's side of the ROS 2 bridge tests on Fast DDS: a BARN world in real time "
      "behind ROS 2's topics."};
  AddFlags(&app, &options);
  CLI11_PARSE(app, argc, argv);
  if (absl::Status s = CheckProfile(options.allow_default_transport); !s.ok()) return Fail(s);
  absl::StatusOr<peer::FastDdsPeerOptions> p = PeerOptions(options);
  if (!p.ok()) return Fail(p.status());
  absl::StatusOr<std::unique_ptr<robot_bridge::RealtimeSimLoop>> loop =
      robot_bridge::RealtimeSimLoop::Create(options.sim);
  if (!loop.ok()) return Fail(loop.status());
  absl::StatusOr<std::vector<peer::Goal>> goals = Goals(options, **loop);
  if (!goals.ok()) return Fail(goals.status());
  peer::PeerChecks checks(options.checks, *std::move(goals));
  SignalThread signals(&checks, options.checks.measure_stop);
  return Run(loop->get(), &checks, *p, signals);
}
