#include "sim/pick/external_planner.h"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include "sim/pick/gripper_model.h"

namespace binpick::sim {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kStderrTail = 2048;

void CloseFd(int* fd) {
  if (*fd >= 0) ::close(*fd);
  *fd = -1;
}

std::string Short(const std::string& text, std::size_t n = 200) {
  std::string s = text.substr(0, n);
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s + (text.size() > n ? "..." : "");
}

// Writes as much of `data` from `*offset` as the non-blocking pipe takes, with SIGPIPE
// blocked in this thread (a planner that closes its input early must not kill binpick).
// False when the reader is gone.
bool WriteSome(int fd, const std::string& data, std::size_t* offset) {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  bool alive = true;
  while (*offset < data.size()) {
    const ssize_t n = ::write(fd, data.data() + *offset, data.size() - *offset);
    if (n > 0) {
      *offset += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    alive = false;  // EPIPE or another error: stop feeding it
    break;
  }
  if (!alive) {
    // Consume the SIGPIPE this thread raised, if any, before unblocking.
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return alive;
}

std::vector<double> Numbers(const nlohmann::json& v, std::size_t count) {
  if (!v.is_array() || v.size() != count) return {};
  std::vector<double> out;
  for (const auto& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) return {};
    out.push_back(x.get<double>());
  }
  return out;
}

// A started planner: its process (group) id and our ends of its pipes (-1: closed).
struct PlannerChild {
  pid_t pid = -1;
  int in = -1, out = -1, err = -1;
};

// Forks `sh -c command` with its stdin, stdout and stderr on pipes, in its own process
// group; false (and *error) when the pipes or the fork fail.
bool StartPlanner(const std::string& command, PlannerChild* child, std::string* error) {
  int in[2] = {-1, -1}, out[2] = {-1, -1}, err[2] = {-1, -1};
  if (pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0) {
    for (int* fd : {&in[0], &in[1], &out[0], &out[1], &err[0], &err[1]}) CloseFd(fd);
    *error = std::string("cannot create pipes: ") + std::strerror(errno);
    return false;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    for (int* fd : {&in[0], &in[1], &out[0], &out[1], &err[0], &err[1]}) CloseFd(fd);
    *error = std::string("cannot fork: ") + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    setpgid(0, 0);
    dup2(in[0], 0);
    dup2(out[1], 1);
    dup2(err[1], 2);
    // A clean signal state for the planner: nothing blocked (a worker thread may block
    // SIGINT and SIGTERM), default dispositions.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    for (const int sig : {SIGPIPE, SIGINT, SIGTERM, SIGQUIT, SIGHUP}) signal(sig, SIG_DFL);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);  // also here: whichever runs first
  CloseFd(&in[0]);
  CloseFd(&out[1]);
  CloseFd(&err[1]);
  fcntl(in[1], F_SETFL, fcntl(in[1], F_GETFL) | O_NONBLOCK);
  child->pid = pid;
  child->in = in[1];
  child->out = out[0];
  child->err = err[0];
  return true;
}

// How the exchange with the planner ended.
struct PlannerEnd {
  bool exited = false, timed_out = false, too_large = false;
  int status = 0;        ///< wait4's status once exited.
  rusage usage{};        ///< wait4's resource usage once exited.
  std::string err_text;  ///< the tail of its stderr.
};

double CpuSeconds(const rusage& u) {
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

// Feeds `input` to the planner and collects its stdout (into *output) and stderr until it
// exited and closed them, the deadline passed, or the reply grew too large.
PlannerEnd ExchangeWithPlanner(PlannerChild* child, const std::string& input,
                               Clock::time_point deadline, std::string* output) {
  PlannerEnd end;
  std::size_t written = 0;
  if (input.empty()) CloseFd(&child->in);
  Clock::time_point exit_time{};
  char buffer[65536];
  while (child->out >= 0 || child->err >= 0 || !end.exited) {
    if (!end.exited) {
      const pid_t w = wait4(child->pid, &end.status, WNOHANG, &end.usage);
      if (w == child->pid) {
        end.exited = true;
        exit_time = Clock::now();
      }
    }
    const auto now = Clock::now();
    if (now >= deadline) {
      end.timed_out = true;
      break;
    }
    // A planner that exited but left a child holding its output: one more second.
    if (end.exited && now - exit_time > std::chrono::seconds(1)) break;
    pollfd fds[3];
    nfds_t n = 0;
    if (child->out >= 0) fds[n++] = {child->out, POLLIN, 0};
    if (child->err >= 0) fds[n++] = {child->err, POLLIN, 0};
    if (child->in >= 0) fds[n++] = {child->in, POLLOUT, 0};
    // Short waits while the process runs without open pipes (so its exit is seen soon).
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count();
    const int wait_ms =
        static_cast<int>(std::min<long long>(n == 0 || end.exited ? 10 : 100, left + 1));
    const int ready = poll(fds, n, wait_ms);
    if (ready < 0 && errno != EINTR) break;
    for (nfds_t i = 0; i < n && ready > 0; ++i) {
      if (fds[i].revents == 0) continue;
      if (fds[i].fd == child->in) {
        if (!WriteSome(child->in, input, &written) || written == input.size()) CloseFd(&child->in);
        continue;
      }
      const ssize_t got = ::read(fds[i].fd, buffer, sizeof buffer);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        if (fds[i].fd == child->out)
          CloseFd(&child->out);
        else
          CloseFd(&child->err);
        continue;
      }
      const std::string chunk(buffer, static_cast<std::size_t>(got));
      if (fds[i].fd == child->out) {
        *output += chunk;
        if (output->size() > kMaxReplyBytes) end.too_large = true;
      } else {
        end.err_text += chunk;
        if (end.err_text.size() > 2 * kPlannerLogBytes) {
          end.err_text.erase(0, end.err_text.size() - kPlannerLogBytes);
        }
      }
    }
    if (end.too_large) break;
  }
  return end;
}

// Why the planner failed, or "" when it exited with status 0; sets result->exit_status.
std::string DescribePlannerEnd(const PlannerEnd& end, double timeout_s,
                               PlannerProcessResult* result) {
  const std::string said =
      result->stderr_tail.empty() ? "" : " (stderr: " + Short(result->stderr_tail) + ")";
  if (end.timed_out) {
    return "timed out after " + std::to_string(timeout_s) + " s; process group killed" + said;
  }
  if (end.too_large)
    return "reply larger than " + std::to_string(kMaxReplyBytes) + " bytes; killed";
  const int status = end.status;
  if (WIFSIGNALED(status)) {
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")" + said;
  }
  if (!WIFEXITED(status)) return "ended abnormally";
  result->exit_status = WEXITSTATUS(status);
  if (result->exit_status == 0) return "";
  const int st = result->exit_status;
  std::string why;
  if (st == 127) why = " (command not found?)";
  // The shell reports a command killed by signal N as status 128 + N.
  if (st > 128 && st < 128 + 65) {
    why = " (killed by signal " + std::to_string(st - 128) + ", " + strsignal(st - 128) + ")";
  }
  return "exited with status " + std::to_string(st) + why + said;
}

// The reply's "protocol" (v2 when absent) and, for v2, its "info" object; false (and
// *error) for an unknown protocol or a bad or oversized info.
bool ReadReplyHeader(const nlohmann::json& j, PlannerReplyExtras* extras, std::string* error) {
  extras->protocol = kPlannerProtocol;
  if (j.contains("protocol")) {
    const nlohmann::json& p = j["protocol"];
    if (!p.is_string() || (p != kPlannerProtocol && p != kPlannerProtocolV1)) {
      *error = std::string("malformed reply: protocol: expected \"") + kPlannerProtocolV1 +
               "\" or \"" + kPlannerProtocol + "\", got " + Short(p.dump(), 80);
      return false;
    }
    extras->protocol = p.get<std::string>();
  }
  if (extras->protocol != kPlannerProtocol || !j.contains("info")) return true;
  const nlohmann::json& info = j["info"];
  if (!info.is_object()) {
    *error = "malformed reply: info: expected an object, got " + Short(info.dump(), 80);
    return false;
  }
  const std::size_t bytes = info.dump().size();
  if (bytes > kMaxInfoBytes) {
    *error = "malformed reply: info: " + std::to_string(bytes) + " bytes serialised, at most " +
             std::to_string(kMaxInfoBytes);
    return false;
  }
  extras->info = info;
  return true;
}

}  // namespace

PlannerProcessResult RunPlannerProcess(const std::string& command, const std::string& input,
                                       double timeout_s) {
  PlannerProcessResult result;
  const auto start = Clock::now();
  const auto deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  // Start it, talk to it until it ends or the deadline.
  PlannerChild child;
  if (!StartPlanner(command, &child, &result.error)) return result;
  PlannerEnd end = ExchangeWithPlanner(&child, input, deadline, &result.output);
  // Close our ends; kill the whole group (the shell and whatever it started) unless it
  // ended by itself; reap it.
  for (int* fd : {&child.in, &child.out, &child.err}) CloseFd(fd);
  if (!end.exited || end.timed_out || end.too_large) {
    kill(-child.pid, SIGKILL);
    kill(child.pid, SIGKILL);
  }
  if (!end.exited) {
    while (wait4(child.pid, &end.status, 0, &end.usage) < 0 && errno == EINTR) {
    }
  }
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  result.cpu_time_s = CpuSeconds(end.usage);
  const auto tail = [&end](std::size_t n) {
    return end.err_text.size() > n ? end.err_text.substr(end.err_text.size() - n) : end.err_text;
  };
  result.stderr_tail = tail(kStderrTail);
  result.stderr_log = tail(kPlannerLogBytes);
  result.error = DescribePlannerEnd(end, timeout_s, &result);
  return result;
}

std::vector<PlannedGrasp> ParsePlannerReply(const std::string& reply, std::string* error,
                                            PlannerReplyExtras* extras) {
  error->clear();
  PlannerReplyExtras own;
  if (extras == nullptr) extras = &own;
  *extras = PlannerReplyExtras{};
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(reply);
  } catch (const nlohmann::json::exception&) {
    *error = reply.empty() ? "malformed reply: empty standard output"
                           : "malformed reply: not JSON: '" + Short(reply, 80) + "'";
    return {};
  }
  if (!j.is_object()) {
    *error = "malformed reply: expected a JSON object, got " + Short(j.dump(), 80);
    return {};
  }
  if (j.contains("error")) {
    *error = "planner reported an error: " +
             Short(j["error"].is_string() ? j["error"].get<std::string>() : j["error"].dump());
    return {};
  }
  if (!j.contains("grasps") || !j["grasps"].is_array()) {
    *error = "malformed reply: expected \"grasps\": [...]";
    return {};
  }
  if (!ReadReplyHeader(j, extras, error)) return {};
  const bool v2 = extras->protocol == kPlannerProtocol;
  std::vector<PlannedGrasp> grasps;
  for (std::size_t i = 0; i < j["grasps"].size(); ++i) {
    const nlohmann::json& g = j["grasps"][i];
    const std::string at = "malformed reply: grasps[" + std::to_string(i) + "]";
    if (!g.is_object()) {
      *error = at + ": expected an object";
      return {};
    }
    PlannedGrasp p;
    const struct {
      const char* key;
      Eigen::Vector3d* value;
      bool unit;
    } vectors[] = {{"position", &p.position_W, false},
                   {"approach", &p.approach_W, true},
                   {"closing", &p.closing_W, true}};
    for (const auto& v : vectors) {
      const std::vector<double> x =
          g.contains(v.key) ? Numbers(g[v.key], 3) : std::vector<double>{};
      if (x.empty()) {
        *error = at + "." + v.key + ": expected an array of three finite numbers";
        return {};
      }
      *v.value = Eigen::Vector3d(x[0], x[1], x[2]);
      if (v.unit) {
        if (v.value->norm() < 1e-9) {
          *error = at + "." + v.key + ": expected a non-zero direction";
          return {};
        }
        v.value->normalize();
      }
    }
    for (const auto& [key, value] : {std::pair<const char*, double*>{"opening", &p.opening},
                                     std::pair<const char*, double*>{"score", &p.score}}) {
      if (!g.contains(key) || !g[key].is_number() || !std::isfinite(g[key].get<double>())) {
        *error = at + "." + key + ": expected a finite number";
        return {};
      }
      *value = g[key].get<double>();
    }
    if (!(p.opening > 0.0)) {
      *error = at + ".opening: expected a width > 0 (m), got " + std::to_string(p.opening);
      return {};
    }
    if (v2 && g.contains("pre_grasp_opening")) {
      const nlohmann::json& w = g["pre_grasp_opening"];
      if (!w.is_number() || !std::isfinite(w.get<double>()) || !(w.get<double>() > 0.0)) {
        *error = at + ".pre_grasp_opening: expected a width > 0 (m), got " + Short(w.dump(), 80);
        return {};
      }
      p.pre_grasp_opening = w.get<double>();
    }
    grasps.push_back(p);
  }
  return grasps;
}

nlohmann::ordered_json PlannerRequestJson(const CaptureFiles& files, const core::DepthImage& image,
                                          const Scenario& scenario, std::uint64_t seed) {
  const GripperDef& g = scenario.gripper;
  const Eigen::Vector2d palm = PalmHalfExtents(g);
  nlohmann::ordered_json j;
  j["protocol"] = kPlannerProtocol;
  j["reply_protocols"] = {kPlannerProtocolV1, kPlannerProtocol};
  j["seed"] = seed;
  j["files"] = {{"depth_png", files.depth_png},
                {"camera_json", files.camera_json},
                {"ply", files.ply},
                {"pcd", files.pcd},
                {"pcd_organized", files.pcd_organized}};
  j["camera"] = CaptureCameraJson(image);
  j["camera"]["max_incidence_rad"] = scenario.depth_camera.noise.max_incidence;
  j["gripper"] = {{"type", "parallel_two_finger"},
                  {"finger_length", g.finger_length},
                  {"finger_thickness", g.finger_thickness},
                  {"finger_depth", g.finger_depth},
                  {"max_opening", g.max_opening},
                  {"min_opening_clearance", kMinOpeningClearance},
                  {"approach_margin", g.approach_margin},
                  {"insertion_depth", g.insertion_depth},
                  {"friction", g.pad_friction},
                  {"palm_half_extents", {palm.x(), palm.y()}},
                  {"max_approach_tilt_rad", kMaxApproachTilt}};
  j["bin"] = {{"center", {0.0, 0.0}},
              {"inner_size", scenario.bin.inner_size},
              {"height", scenario.bin.height},
              {"wall_thickness", scenario.bin.wall_thickness},
              {"floor_z", 0.0}};
  j["world_frame"] = "z up, metres; bin inner floor at z = 0, bin axis x = y = 0";
  return j;
}

}  // namespace binpick::sim
